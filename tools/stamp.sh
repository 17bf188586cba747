# Sourced by the scripts that write measurements: sets `commit` (git rev-parse --short HEAD,
# with -dirty when the tree has changes outside results/ and docs/results.md, which the
# measurements themselves write) and `machine` ("<CPU model name>, <nproc> cores").
commit=$(git rev-parse --short HEAD)
[ -z "$(git status --porcelain -- . ':!results' ':!docs/results.md')" ] || commit="$commit-dirty"
model=$(sed -n 's/^model name[[:space:]]*:[[:space:]]*//p' /proc/cpuinfo | head -n 1)
machine="${model:-unknown CPU}, $(nproc) cores"
