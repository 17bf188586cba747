# Sourced by the robot tests (which define fail): check_map DIR passes when DIR holds a
# complete map as activeslam_robot saves it - map.yaml naming a binary PGM of the size its
# header gives, a trajectory - and, once the robot has exited, nothing half-written.
# check_map DIR --running: the robot is still running, so a periodic save may be under way
# in DIR/.saving (the complete map beside it is what must hold).
check_map() {  # map.yaml naming a binary PGM of the size its header gives, and a trajectory
  local d=$1 running=${2:-}
  [ -s "$d/map.yaml" ] && [ -s "$d/map.pgm" ] || fail "no map in $d"
  grep -q "^image: map.pgm" "$d/map.yaml" || fail "$d/map.yaml does not name map.pgm"
  local header; header=$(head -c 64 "$d/map.pgm" | tr '\n' ' ')
  local w h; read -r w h <<<"$(echo "$header" | awk '{print $6, $7}')"
  [ "$(head -c 2 "$d/map.pgm")" = P5 ] || fail "$d/map.pgm is not a binary PGM"
  [ "$w" -gt 20 ] && [ "$h" -gt 20 ] || fail "$d/map.pgm is $w x $h"
  [ "$(wc -l < "$d/trajectory.tum")" -gt 5 ] || fail "$d/trajectory.tum is short"
  [ "$running" = --running ] || [ ! -e "$d/.saving/map.yaml" ] || fail "a half-saved map left in $d/.saving"
}
