format: activeslam-policy-1
? [name]
: d3qn_goal
