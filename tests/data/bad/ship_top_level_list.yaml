# BROKEN ON PURPOSE (tests/test_io.py): ship_top_level_list
# key: 
# expect: top level must be a mapping
- 1
- 2
