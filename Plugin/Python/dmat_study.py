#!/usr/bin/env pvpython
"""The reference-frame study of the Deformable Medial Axis plugin, as a
command: pvpython dmat_study.py INPUT... [options] (--help for them). The
study itself is the package dmat_study/ beside this file (its docstring
describes the outputs); Python code imports that package."""

import os
import sys

if __name__ == "__main__":
    # This folder holds the package; `import dmat_study` finds it (a package
    # comes before a module of the same name) wherever pvpython is started.
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from dmat_study.cli import main

    status = main()
    # Success ends the script normally: under mpiexec pvbatch a sys.exit skips
    # MPI's finalize, and mpiexec reports an abort (exit 1) for a good run.
    if status:
        sys.exit(status)
