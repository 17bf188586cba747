# expect: bad_not_a_map.yaml.*expected a map
just a sentence, not a world
