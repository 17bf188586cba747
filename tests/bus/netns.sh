# Sourced by the multi-process tests: re-runs the calling script inside a private network
# namespace (a fresh loopback only), so no multicast packet can leave the test.
if [ "${ACTIVESLAM_IN_NETNS:-}" != 1 ]; then
  exec unshare --net env ACTIVESLAM_IN_NETNS=1 bash "$0" "$@"
fi
ip link set lo up multicast on
ip route add 224.0.0.0/4 dev lo
# Refuse to go on anywhere but in a namespace holding nothing but the loopback.
if [ "$(ip -o link show | wc -l)" -ne 1 ]; then
  echo "FAIL: not in a private network namespace"; exit 1
fi
URL='udpm://239.255.76.67:7667?ttl=0'
export LCM_DEFAULT_URL=$URL
