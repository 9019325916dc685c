# BROKEN ON PURPOSE (tests/test_io.py): ship_not_yaml
# key: 
# expect: not valid YAML
particulars: [1, 2
