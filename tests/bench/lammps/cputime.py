#!/usr/bin/env python3
"""usage: cputime.py OUTFILE CMD ARGS...: runs CMD, writes its CPU seconds (user + sys, with its
children, microsecond resolution from getrusage) to OUTFILE, exits with CMD's status."""
import resource
import subprocess
import sys

status = subprocess.call(sys.argv[2:])
r = resource.getrusage(resource.RUSAGE_CHILDREN)
with open(sys.argv[1], "w") as f:
    f.write("%.6f\n" % (r.ru_utime + r.ru_stime))
sys.exit(status)
