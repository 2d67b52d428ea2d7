#!/usr/bin/env python3
"""Print the values of KEY... of the JSON object on stdin, space-separated (for shell
scripts reading e.g. `bccvol info --json`)."""
import json
import sys

obj = json.load(sys.stdin)
missing = [k for k in sys.argv[1:] if k not in obj]
if missing:
    sys.exit("json_get.py: expected the key '%s' in the JSON object (it has: %s)" % (missing[0], ", ".join(obj)))
print(" ".join(str(obj[k]) for k in sys.argv[1:]))
