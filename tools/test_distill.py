"""Tests of distill.py: the loss, that a student learns an ensemble's greedy choices, a narrower
student's shape, and that teachers of another observation or shape, and an imported
ensemble's members without the rest of it, are refused (run by ctest as python.distill)."""
import dataclasses
import os
import sys
import tempfile

import torch

sys.path.insert(0, __file__.rsplit("/", 1)[0])
import distill as d  # noqa: E402
import train_dqn as t  # noqa: E402
import validate as v  # noqa: E402


def small(**kw) -> t.Settings:
    return dataclasses.replace(t.Settings(reward="paper", sectors=8, stack=2, hidden=32,
                                          stream_hidden=16), **kw)


def test_the_loss_vanishes_only_for_the_teachers_q_values():
    q = torch.randn(64, 10)
    ds = d.Settings(temperature=0.05, q_weight=1.0)
    loss, kl, mse = d.distill_loss(q.clone(), q, ds)
    assert float(loss) < 1e-6, float(loss)
    # A constant shift keeps the order of the actions (KL 0) but not the values (MSE).
    _, kl, mse = d.distill_loss(q + 0.1, q, ds)
    assert float(kl) < 1e-5 and abs(float(mse) - 0.01) < 1e-6, (float(kl), float(mse))
    # Another order of the actions: the KL term sees it.
    _, kl, _ = d.distill_loss(q[:, torch.randperm(10)], q, ds)
    assert float(kl) > 0.1, float(kl)


def test_a_student_learns_the_ensembles_greedy_choices():
    torch.manual_seed(0)
    s = small(conv_channels=4)
    n_obs = s.sectors * s.stack
    # Teachers whose greedy action depends on the input (a freshly initialised network picks
    # nearly the same action everywhere): each first fitted to its own linear map of it.
    teachers = []
    for _ in range(3):
        m, w = t.make_network(s, n_obs), torch.randn(n_obs, 10)
        opt = torch.optim.Adam(m.parameters(), lr=3e-3)
        for _ in range(300):
            xb = torch.randn(128, n_obs)
            loss = torch.nn.functional.mse_loss(m(xb), xb @ w)
            opt.zero_grad(); loss.backward(); opt.step()
        teachers.append(m.eval())
    student = t.make_network(s, n_obs)
    student.load_state_dict(teachers[0].state_dict())  # as distill.py starts
    x, x_held = torch.randn(4096, n_obs), torch.randn(1024, n_obs)
    with torch.no_grad():
        q_t = torch.stack([m(x) for m in teachers]).mean(0)
        q_held = torch.stack([m(x_held) for m in teachers]).mean(0)
        before = float((student(x_held).argmax(1) == q_held.argmax(1)).float().mean())
    assert len(q_held.argmax(1).unique()) >= 5, "the ensemble's choice hardly depends on the input"

    ds = d.Settings(temperature=0.01)
    opt = torch.optim.Adam(student.parameters(), lr=3e-3)
    for step in range(1000):
        idx = torch.randint(0, len(x), (128,))
        loss, _, _ = d.distill_loss(student(x[idx]), q_t[idx], ds)
        opt.zero_grad(); loss.backward(); opt.step()
    with torch.no_grad():
        after = float((student(x_held).argmax(1) == q_held.argmax(1)).float().mean())
    print(f"agreement with the ensemble's greedy action: {before:.3f} -> {after:.3f}")
    assert after > 0.6 and after > before + 0.25, (before, after)


def test_teacher_weights_make_a_weighted_mean():
    w = d.weights_of(d.Settings(teachers="a,b,c", teacher_weights="5,1,2"), 3)
    assert torch.allclose(w, torch.tensor([5 / 8, 1 / 8, 2 / 8])), w
    assert torch.allclose(d.weights_of(d.Settings(teachers="a,b"), 2), torch.tensor([0.5, 0.5]))
    for bad in ("5,1", "1,0,1", "1,x,1"):
        try:
            d.parse_settings(["--teachers", "a,b,c", "--teacher-weights", bad])
        except SystemExit:
            continue
        raise AssertionError(f"--teacher-weights {bad} for three teachers was accepted")


def test_teachers_of_another_shape_are_refused_by_name():
    with tempfile.TemporaryDirectory() as tmp:
        paths = []
        for i, s in enumerate([small(), small(conv_channels=4)]):
            n_obs = s.sectors * s.stack
            paths.append(os.path.join(tmp, f"t{i}.pt"))
            torch.save(dict(q=t.make_network(s, n_obs).state_dict(), settings=dataclasses.asdict(s),
                            n_obs=n_obs, step=0, episodes=0), paths[-1])
        d.load_teachers(paths[:1])  # one alone is fine
        try:
            d.load_teachers(paths)
        except SystemExit as e:
            assert "t1.pt: conv_channels is 4" in str(e), str(e)
        else:
            raise AssertionError("teachers of two shapes were accepted")


def test_a_narrower_student_has_its_own_widths():
    s = small()
    narrow = d.student_settings(d.Settings(student_hidden=8, student_stream_hidden=4), s)
    assert (narrow.hidden, narrow.stream_hidden) == (8, 4) and narrow.sectors == s.sectors
    assert d.student_settings(d.Settings(), s) == s  # 0: the teacher's, and its weights
    q = t.make_network(narrow, s.sectors * s.stack)
    assert q.body[0].out_features == 8 and q.value[0].out_features == 4
    try:
        d.parse_settings(["--teachers", "a", "--student-hidden", "-1"])
    except SystemExit:
        return
    raise AssertionError("--student-hidden -1 was accepted")


def test_an_imported_ensembles_members_count_only_all_together():
    def member(k, n=2, h="0x1"):
        about = dict(imported=dict(model="models/x.onnx", onnx_fnv1a64=h,
                                   ensemble=dict(member=k, members=n)))
        return v.Member(f"m{k}.pt", None, None, [], about)
    other = v.Member("o.pt", None, None, [], {})
    v.check_ensemble_members([member(1), member(2)], [0.5, 0.5], "t")
    v.check_ensemble_members([member(1), other, member(2)], [0.25, 0.5, 0.25], "t")
    for members, weights in [([member(1)], [1.0]), ([member(1), other], [0.5, 0.5]),
                             ([member(1), member(2)], [0.6, 0.4]),
                             ([member(1), member(1)], [0.5, 0.5])]:
        try:
            v.check_ensemble_members(members, weights, "t")
        except SystemExit as e:
            assert "models/x.onnx" in str(e) and "all 2 must be there" in str(e), str(e)
            continue
        raise AssertionError(f"{[m.path for m in members]} with weights {weights} was accepted")


if __name__ == "__main__":
    from testing import run_tests
    run_tests(globals())
