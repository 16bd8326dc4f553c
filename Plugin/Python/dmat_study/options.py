"""The study's settings: the command line, the Options object (also made by
the macro), and their checks. The fit's own parameters (--spheres,
--arap-weight, --update-arap-weight, --max-iterations, --tolerance) take their
defaults and ranges from the DeformableMedialMesh proxy (its server-manager
XML), not from here: a value not given is the filter's default."""

import argparse
import math
import os
import re

from .messages import PROG, StudyError, say

DEFAULT_REFERENCES = (0, 18)
DEFAULT_OUT = os.path.join("out", "study")
AUTO_PARALLEL_MIN = 5  # --jobs auto runs worker processes from this many references on
MACRO_FILE = "DeformableMedialAxisStudy.py"
CORRESPONDENCES = ("squared", "signed")  # CorrespondenceRule 0 and 1, as dmat-fit names them

# option attribute, command-line flag, DeformableMedialMesh property
FIT_PARAMETERS = (
    ("spheres", "--spheres", "NumberOfSpheres"),
    ("sequence_spheres", "--sequence-spheres", "SequencePlacedSpheres"),
    ("arap_weight", "--arap-weight", "ARAPWeight"),
    ("update_arap_weight", "--update-arap-weight", "ARAPWeightAfterUpdates"),
    ("max_iterations", "--max-iterations", "MaxIterations"),
    ("tolerance", "--tolerance", "ConvergenceTolerance"),
)


class DeprecatedRule(argparse.Action):
    """--rule, the old name of --correspondence: still accepted, with a note."""

    def __call__(self, parser, namespace, values, option_string=None):
        say("note: --rule is deprecated: use --correspondence %s (the name dmat-fit uses)" % values)
        setattr(namespace, "correspondence", values)


def build_parser():
    p = argparse.ArgumentParser(
        prog=PROG,
        description="Reference-frame study of the Deformable Medial Axis plugin: fits the "
        "animated surface with each reference frame, writes errors.csv, the per-frame error "
        "plot reference_frames.png and heatmaps of the per-vertex error.",
        epilog="A .ma (--medial) is tied to the frame it was built on: with --medial give one "
        "reference frame (the frame the .ma was made on; default 0). The fit's parameters "
        "default to the Deformable Medial Mesh filter's and are checked against its ranges. "
        "Heatmaps need a display: run under xvfb-run -a -s \"-screen 0 1280x1024x24\" "
        "pvpython ... without one.")
    p.add_argument("inputs", nargs="*", metavar="INPUT",
                   help="a folder of OBJ frames, OBJ files (one per frame) or a .pvd")
    p.add_argument("--reference-frames", nargs="+", metavar="K",
                   help="0-based reference frames (default: 0 18; frames past the end are "
                   "clamped to the last one, with a message), or 'all' for every frame")
    p.add_argument("--spheres", type=int, help="spheres of the medial mesh built on each "
                   "reference frame (the filter's NumberOfSpheres; default 200)")
    p.add_argument("--sequence-spheres", type=float, metavar="F",
                   help="the fraction of those spheres placed by the whole sequence after the "
                   "fit (the filter's SequencePlacedSpheres, dmat-fit --sequence-spheres; "
                   "default 0.1, 0: all from the reference frame)")
    p.add_argument("--medial", metavar="REF.ma",
                   help="the reference medial mesh (instead of building one); made on the one "
                   "reference frame given")
    p.add_argument("--arap-weight", type=float, help="the filter's ARAPWeight (default 0.1)")
    p.add_argument("--update-arap-weight", type=float,
                   help="the filter's ARAPWeightAfterUpdates, w after footprint updates (default 0.01)")
    p.add_argument("--max-iterations", type=int, help="the filter's MaxIterations (default 50)")
    p.add_argument("--tolerance", type=float,
                   help="the filter's ConvergenceTolerance (default 1e-6)")
    p.add_argument("--no-radii", action="store_true", help="OptimizeRadii off (stage 1 only)")
    p.add_argument("--correspondence", choices=CORRESPONDENCES,
                   help="the filter's CorrespondenceRule: squared (the appendix's, default) or "
                   "signed, as dmat-fit --correspondence")
    p.add_argument("--rule", choices=CORRESPONDENCES, action=DeprecatedRule,
                   help="deprecated name of --correspondence")
    p.add_argument("--baseline-stride", type=int, default=0, metavar="K",
                   help="the per-frame baseline on every K-th frame (0, 1, 2, ...): an "
                   "independent medial axis transform of that frame at the same sphere count "
                   "(each frame its own connectivity), in errors.csv and as a grey curve in "
                   "reference_frames.png (default 0: none)")
    p.add_argument("--out", default=DEFAULT_OUT, help="output folder (default out/study)")
    p.add_argument("--heatmap-frames", nargs="+", metavar="F",
                   help="frames of the heatmaps (default: the reference frames and the worst "
                   "frame, the one with the largest mean error)")
    p.add_argument("--heatmap-references", nargs="+", metavar="K",
                   help="reference frames with heatmaps (default: every reference frame when "
                   "there are at most 4, else the best and the worst)")
    p.add_argument("--no-heatmaps", action="store_true", help="no heatmaps (no display needed)")
    p.add_argument("--color-max", type=float, metavar="FRACTION",
                   help="top of the shared heatmap colour scale, a fraction of the diagonal "
                   "(default: the 99th percentile of the vertex errors shown; above it: dark red)")
    p.add_argument("--jobs", default="auto",
                   help="processes fitting reference frames in parallel: a number, or auto "
                   "(the CPU count from %d reference frames on, else 1)" % AUTO_PARALLEL_MIN)
    p.add_argument("--no-cache", action="store_true",
                   help="do not keep the frames in memory (TemporalCache) between fits")
    p.add_argument("--install-macro", action="store_true",
                   help="copy the ParaView macro %s into ~/.config/ParaView/Macros/ and exit"
                   % MACRO_FILE)
    p.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    return p


def parse_frames(tokens, option, allow_all):
    """'0 18', '0,18' or 'all' -> list of ints / 'all' (None when not given)."""
    if tokens is None:
        return None
    items = [part for token in tokens for part in token.replace(",", " ").split()]
    if allow_all and len(items) == 1 and items[0].lower() == "all":
        return "all"
    if not items:
        raise StudyError("%s: no frame given" % option, 2)
    frames = []
    for item in items:
        if not re.fullmatch(r"[0-9]+", item):
            raise StudyError("bad %s value %r: give 0-based frame numbers%s"
                             % (option, item, " or 'all'" if allow_all else ""), 2)
        frames.append(int(item))
    return frames


class Options:
    """The study's settings (parsed arguments, or the macro's). The fit's
    parameters left at None take the filter's defaults."""

    def __init__(self, **kw):
        self.inputs = []
        self.references = None          # list of ints, 'all' or None (default)
        self.spheres = None
        self.sequence_spheres = None
        self.medial = None
        self.arap_weight = None
        self.update_arap_weight = None
        self.max_iterations = None
        self.tolerance = None
        self.optimize_radii = True
        self.correspondence = None      # 'squared', 'signed' or None (the filter's)
        self.out = DEFAULT_OUT
        self.heatmap_frames = None
        self.heatmap_references = None
        self.heatmaps = True
        self.color_max = None
        self.jobs = "auto"
        self.baseline_stride = 0
        self.cache = True
        for key, value in kw.items():
            if not hasattr(self, key):
                raise TypeError("unknown study option %r" % key)
            setattr(self, key, value)

    @classmethod
    def from_args(cls, a):
        return cls(inputs=list(a.inputs),
                   references=parse_frames(a.reference_frames, "--reference-frames", True),
                   spheres=a.spheres, sequence_spheres=a.sequence_spheres, medial=a.medial, arap_weight=a.arap_weight,
                   update_arap_weight=a.update_arap_weight,
                   max_iterations=a.max_iterations, tolerance=a.tolerance,
                   optimize_radii=not a.no_radii, correspondence=a.correspondence, out=a.out,
                   heatmap_frames=parse_frames(a.heatmap_frames, "--heatmap-frames", False),
                   heatmap_references=parse_frames(a.heatmap_references,
                                                   "--heatmap-references", False),
                   heatmaps=not a.no_heatmaps, color_max=a.color_max, jobs=a.jobs,
                   baseline_stride=a.baseline_stride,
                   cache=not a.no_cache)

    def validate(self, limits):
        """Checked before any work. `limits`: {property: (default, minimum,
        maximum)} of the filter (pipeline.fit_parameter_limits)."""
        for attribute, flag, prop in FIT_PARAMETERS:
            value = getattr(self, attribute)
            if value is None:
                continue
            _, low, high = limits[prop]
            if not (isinstance(value, (int, float)) and math.isfinite(value)
                    and (low is None or value >= low) and (high is None or value <= high)):
                if high is None:
                    bound = "at least %s" % low
                elif low is None:
                    bound = "at most %s" % high
                else:
                    bound = "in [%s, %s]" % (low, high)
                raise StudyError("%s %s: the filter's %s must be %s"
                                 % (flag, value, prop, bound), 2)
        if not (isinstance(self.baseline_stride, int) and self.baseline_stride >= 0):
            raise StudyError("--baseline-stride %r: 0 (none) or a positive frame stride"
                             % (self.baseline_stride,), 2)
        if self.correspondence not in (None,) + CORRESPONDENCES:
            raise StudyError("--correspondence %r: squared or signed" % (self.correspondence,), 2)
        if self.color_max is not None and not (self.color_max > 0 and math.isfinite(self.color_max)):
            raise StudyError("--color-max %g: must be a positive fraction" % self.color_max, 2)
        for flag, value in (("--out", self.out), ("--medial", self.medial)):
            if isinstance(value, str) and value.startswith("--"):
                raise StudyError("%s %r: a value that starts with -- is an option, not a "
                                 "path (write ./%s for a file of that name)" % (flag, value, value), 2)
        if str(self.jobs) != "auto":
            try:
                jobs = int(self.jobs)
            except ValueError:
                jobs = 0
            if jobs < 1:
                raise StudyError("--jobs %r: a positive number or auto" % (self.jobs,), 2)
        if self.medial is not None:
            if not os.path.isfile(self.medial):
                raise StudyError("--medial %s: no such file" % self.medial)
            if self.references == "all" or (self.references is not None and len(self.references) > 1):
                raise StudyError(
                    "--medial %s: a .ma is tied to the frame it was built on, so only one "
                    "reference frame makes sense with it (give --reference-frames K, the frame "
                    "the .ma was made on; without --medial the study builds a medial mesh on "
                    "every reference frame)" % self.medial, 2)

    def filter_properties(self):
        """The DeformableMedialMesh properties this study sets (the others keep
        the filter's defaults)."""
        props = {prop: getattr(self, attribute) for attribute, _, prop in FIT_PARAMETERS
                 if getattr(self, attribute) is not None}
        props["OptimizeRadii"] = 1 if self.optimize_radii else 0
        if self.correspondence is not None:
            props["CorrespondenceRule"] = CORRESPONDENCES.index(self.correspondence)
        return props
