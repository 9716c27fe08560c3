"""Writes crates/mcrt/src/scene/load/xml/cie1931.in: the CIE 1931 2-degree colour matching
functions x, y, z and the CIE D65 illuminant (divided by 99, as Mitsuba scales it) at every
nanometre from 360 to 830 (the standards' tables), as Mitsuba 3 evaluates them, one line
`[x, y, z, d65]` per wavelength. Run once with Mitsuba 3 installed
(`pip install mitsuba`); the output is committed and the build does not need Mitsuba."""
import sys
import mitsuba as mi

mi.set_variant("scalar_rgb")
out = sys.argv[1] if len(sys.argv) > 1 else "crates/mcrt/src/scene/load/xml/cie1931.in"
with open(out, "w") as f:
    f.write("// CIE 1931 2-degree colour matching functions, 360..=830 nm in steps of 1 nm,\n")
    f.write("// and D65 / 99: x, y, z, d65 per line (scripts/mitsuba/cie1931_table.py).\n[\n")
    for w in range(360, 831):
        x, y, z = mi.cie1931_xyz(float(w))
        d = mi.cie_d65(float(w))
        f.write(f"    [{x!r}, {y!r}, {z!r}, {d!r}],\n")
    f.write("]\n")
