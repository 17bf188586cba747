# Sourced by the scripts that write measurements: sets `commit` (git rev-parse --short HEAD,
# with -dirty when the tree has changes outside what the measurements themselves write:
# results/, docs/results.md and tools/explore_bench.sh's coverage plots) and `machine`
# ("<CPU model name>, <nproc> cores").
commit=$(git rev-parse --short HEAD)
[ -z "$(git status --porcelain -- . ':!results' ':!docs/results.md' \
    ':!docs/img/explore_coverage_seed*.png')" ] || commit="$commit-dirty"
model=$(sed -n 's/^model name[[:space:]]*:[[:space:]]*//p' /proc/cpuinfo | head -n 1)
machine="${model:-unknown CPU}, $(nproc) cores"
