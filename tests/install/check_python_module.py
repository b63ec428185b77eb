"""Run by run_install_test.cmake: the installed module imports from the prefix and works."""
import sys
from fractions import Fraction

import certgrasp

prefix = sys.argv[1]
assert certgrasp.__file__.startswith(prefix), (certgrasp.__file__, prefix)
rows = []
for i in range(6):
    for s in (1, -1):
        rows.append([s if j == i else 0 for j in range(6)])
q = certgrasp.wrench_quality(rows)
assert q.force_closure and q.quality_squared == Fraction(1, 6), q
print(certgrasp.__file__, "Q^2 =", q.quality_squared)
