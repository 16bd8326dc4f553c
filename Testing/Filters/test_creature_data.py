"""Data/creature and Data/creature-curl are what Data/make_creature.py writes:
the generator run into a temporary folder reproduces the committed files byte
for byte (it is deterministic), and its --check passes on them (closed,
manifold, the same triangles in every frame, outward, no self-intersection in
any frame)."""
import filecmp
import os
import subprocess
import tempfile

import dmat_testing as t

GENERATOR = os.path.join(t.SOURCE_DIR, "Data", "make_creature.py")
PVPYTHON = os.environ.get("DMAT_PVPYTHON", "pvpython")  # sys.executable is vtkpython here
SEQUENCES = [("walk", "creature", 36), ("curl", "creature-curl", 24)]


def reproduce(motion, folder, frames):
    committed = os.path.join(t.SOURCE_DIR, "Data", folder)
    names = sorted(os.listdir(committed))
    assert "creature.pvd" in names and len([n for n in names if n.endswith(".vtp")]) == frames, \
        (folder, names)
    subprocess.run([PVPYTHON, GENERATOR, "--motion", motion, "--check-only", "--out", committed],
                   check=True)
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([PVPYTHON, GENERATOR, "--motion", motion, "--out", out], check=True,
                       stdout=subprocess.DEVNULL)
        written = sorted(os.listdir(out))
        assert written == names, (folder, written, names)
        match, mismatch, errors = filecmp.cmpfiles(committed, out, names, shallow=False)
        assert not mismatch and not errors, (folder, mismatch, errors)
    print("test_creature_data: Data/%s: %d files reproduced byte for byte" % (folder, len(names)))


def main():
    for motion, folder, frames in SEQUENCES:
        reproduce(motion, folder, frames)


if __name__ == "__main__":
    main()
