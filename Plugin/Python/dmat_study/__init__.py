"""dmat_study: which reference frame? The reference-frame study of the
Deformable Medial Axis plugin (Sec. 4 and Figure 2 of the appendix).

For every reference frame asked for, DeformableMedialMesh fits one medial mesh
to the whole animated surface, with the reference medial mesh built on that
frame (the medial axis transform with --spheres spheres, or the --medial .ma),
and the per-frame errors are collected. Writes into --out:

  errors.csv            reference_frame,frame,mean,rms,max (fractions of the
                        reference frame's bounding-box diagonal, full precision;
                        the filter's Frame Errors table)
  reference_frames.png  per-frame error curves, one colour per reference frame,
                        mean (solid, top) and max (dashed, bottom), in percent
  heatmap_refRR_frameFF.png  the surface coloured by RelativeReconstructionError
                        (in percent; one colour scale shared by all heatmaps,
                        0 .. the 99th percentile of their vertex errors, or
                        --color-max) beside the fitted envelope
                        (MedialMeshEnvelope); listed with their numbers and the
                        shared scale in heatmaps.csv
  best_reference.csv, best_reference.png  (with --reference-frames all) the
                        sequence mean and max error against the reference frame
  summary.txt           the summary printed at the end (with the timings)

The folder is checked before any work; every file is written to a temporary
name and put in place when the whole study has succeeded, and then the files
of an earlier study there that this one did not write are removed (with a
note). A study that fails leaves the folder as it was.

Usage (pvpython, with the plugin found through PV_PLUGIN_PATH or next to the
study in the build or install tree):

  pvpython dmat_study.py INPUT... [--reference-frames 0 18 | all] [--spheres N]
      [--medial REF.ma] [--arap-weight W] [--update-arap-weight W]
      [--max-iterations N] [--tolerance T]
      [--no-radii] [--correspondence squared|signed] [--out out/study]
      [--heatmap-frames F...] [--heatmap-references R...] [--no-heatmaps]
      [--color-max FRACTION] [--jobs N] [--install-macro]

INPUT is a folder of OBJ frames (ordered by the digits in their names; a name
without digits among numbered frames is refused), a list of OBJ files (in the
order given) or a .pvd. The fit's parameters default to the filter's and are
checked against its ranges (DeformableMedialMesh.xml); --rule is the old name
of --correspondence. Heatmaps need a display (an X server): run under
  xvfb-run -a -s "-screen 0 1280x1024x24" pvpython dmat_study.py ...
on a machine without one; without it they are skipped with a message and the
rest is written.

With --medial REF.ma the .ma is the reference medial mesh of every fit; a .ma
is tied to the frame it was built on, so give that one frame
(--reference-frames K, default 0); several are refused.

--reference-frames all fits every frame as the reference (a new medial mesh
on each): with --jobs auto (the default) in as many worker pvpython processes
as there are CPUs, each reading the input once; it adds best_reference.csv and
best_reference.png and prints the best reference frame (the lowest sequence
mean of the per-frame mean error). Heatmaps then show the best and the worst
reference frame. A reference frame whose fit fails is reported and left out.

The macro: in the ParaView GUI, Macros > Import new macro... and pick
DeformableMedialAxisStudy.py (next to dmat_study.py), or run
  pvpython dmat_study.py --install-macro
which copies it into ~/.config/ParaView/Macros/ (seen at the next start of
paraview). Select the animated surface in the Pipeline Browser (a reader, or
a Deformable Medial Mesh filter, whose input and parameters are then used) and
run Macros > DeformableMedialAxisStudy: it runs the study with the defaults
on it, writes into ~/dmat-study/<name>-<date>-<time>/ (or $DMAT_STUDY_OUT),
prints that folder and opens reference_frames.png in a new layout tab.
Python: import dmat_study; dmat_study.main([...]) (the command line, returns
the exit status), dmat_study.run_study(dmat_study.Options(...), source=proxy),
dmat_study.run_macro().

Exit status: 0 done, 1 bad input (files, a failed fit of every reference
frame), 2 bad arguments; the reason is one line 'dmat_study: error: ...'.

The modules: options (the command line and its checks), inputs (INPUT ->
frames), messages, pipeline (the plugin, the proxies' owner, the sequence,
the fitters), workers (the parallel sweep), outputs (the output folder),
plots, heatmaps, study (run_study and its steps), macro, cli (main).
"""

from .cli import main
from .macro import install_macro, run_macro
from .messages import StudyError
from .options import Options
from .study import run_study

__all__ = ["main", "run_study", "run_macro", "install_macro", "Options", "StudyError"]
