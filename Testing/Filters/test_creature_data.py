"""Data/creature is what Data/make_creature.py writes: the generator run into a
temporary folder reproduces the committed files byte for byte (it is
deterministic), and its --check passes on them (closed, manifold, the same
triangles in every frame, outward, no self-intersection in frame 0)."""
import filecmp
import os
import subprocess
import tempfile

import dmat_testing as t

CREATURE = os.path.join(t.SOURCE_DIR, "Data", "creature")
GENERATOR = os.path.join(t.SOURCE_DIR, "Data", "make_creature.py")
PVPYTHON = os.environ.get("DMAT_PVPYTHON", "pvpython")  # sys.executable is vtkpython here


def main():
    names = sorted(os.listdir(CREATURE))
    assert "creature.pvd" in names and len([n for n in names if n.endswith(".vtp")]) == 36, names
    subprocess.run([PVPYTHON, GENERATOR, "--check-only", "--out", CREATURE], check=True)
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([PVPYTHON, GENERATOR, "--out", out], check=True,
                       stdout=subprocess.DEVNULL)
        written = sorted(os.listdir(out))
        assert written == names, (written, names)
        match, mismatch, errors = filecmp.cmpfiles(CREATURE, out, names, shallow=False)
        assert not mismatch and not errors, (mismatch, errors)
    print("test_creature_data: %d files reproduced byte for byte" % len(names))


if __name__ == "__main__":
    main()
