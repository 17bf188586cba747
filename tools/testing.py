"""The tiny runner of the tools' test files (ctest runs each file as one test)."""
import sys


def run_tests(namespace: dict) -> None:
    """Runs every test_* function in `namespace`, reports each, exits 1 if any failed."""
    tests = [v for k, v in sorted(namespace.items()) if k.startswith("test_")]
    failed = 0
    for fn in tests:
        try:
            fn()
            print("PASS", fn.__name__)
        except Exception as e:  # report every failure, then fail the run
            failed += 1
            print("FAIL", fn.__name__, type(e).__name__, e)
    print("%d passed, %d failed" % (len(tests) - failed, failed))
    sys.exit(1 if failed else 0)
