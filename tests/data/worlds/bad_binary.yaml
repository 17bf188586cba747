# expect: bad_binary.yaml:2: .*unknown key
ÿþ{{[[::
