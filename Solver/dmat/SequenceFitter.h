#pragma once
// The sequence driver (METHOD.md): correspondences in the reference frame,
// then every frame fitted forwards and backwards from the reference frame,
// each warm-started from its neighbour, with per-vertex and per-frame errors.
#include "dmat/FitParameters.h"
#include "dmat/FrameFitter.h"
#include "dmat/MedialMesh.h"
#include "dmat/ReconstructionError.h"
#include "dmat/SurfaceValidation.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace dmat
{
/// Frames loaded on demand, so a caller need not hold them all at once.
struct FrameSource
{
  int frameCount = 0;
  /// Frame k's surface (0-based); may throw (e.g. a bad file), which aborts
  /// the fit with that error.
  std::function<TriangleSurface(int frame)> load;
  /// Optional: frame k's name (e.g. its file), shown beside the index in
  /// error messages ("frame 30 (0031.obj) has different triangles ...").
  std::vector<std::string> names;
};

/// A FrameSource over surfaces in memory.
FrameSource framesInMemory(const std::vector<TriangleSurface>& frames);

struct FrameResult
{
  int frame = -1;
  std::vector<Vec3> centers;
  std::vector<double> radii;
  /// Per vertex: distance to the envelope of this frame's medial mesh, and
  /// the primitive nearest it there (smallest signed distance: the one
  /// defining the envelope at the vertex).
  std::vector<double> vertexErrors;
  std::vector<int> vertexPrimitives;
  ErrorStats errors; ///< relative to the reference frame's bounding-box diagonal
  int iterations = 0; ///< stage 1 + stage 2
  int stage1Iterations = 0;
  int stage2Iterations = 0;
  double energy = 0.0;
  int boundedSteps = 0;
  int radiiAtBound = 0;
  bool stage2Rejected = false; ///< stage 2 ran away and the frame kept stage 1 (FrameFit)
  /// FrameFit::strongPriorRefit: fitted again with arapWeight throughout.
  bool strongPriorRefit = false;
  /// The fit from the start chosen dropped stage 2 or left a sphere outside
  /// the frame (envelopeRanAway), and the frame's fit is the one from the
  /// other start (the neighbour's fit or the carried reference mesh).
  bool otherStartTaken = false;
  int rounds = 0;     ///< FrameFit::rounds
  int keptRound = 0;  ///< FrameFit::keptRound
  int dampingRetries = 0; ///< FrameFit::dampingRetries (of both starts' fits when both ran)
  /// SequenceFit::keepFrameAsIs: the spheres are the given ones, not fitted.
  bool notRefitted = false;
  /// The start taken (FrameStart::Neighbour or ::Transferred; the reference
  /// frame starts from the reference medial mesh and reports Transferred;
  /// fitFrameFrom reports Given).
  FrameStart start = FrameStart::Transferred;
  double fitSeconds = 0.0;
  double errorSeconds = 0.0;
};

struct SequenceResult
{
  int referenceFrame = 0;
  double referenceDiagonal = 0.0;
  std::vector<Primitive> primitives;
  /// Per vertex of the frames (an unreferenced vertex's has primitive -1).
  std::vector<Correspondence> correspondences;
  /// Vertices no triangle uses: not fitted, not in the bounding box or the
  /// error statistics; their per-vertex errors are NaN, their primitives -1.
  int unreferencedVertices = 0;
  /// The reference medial mesh as given, measured on the reference frame
  /// (the output for the reference frame is its fit; see METHOD.md).
  ErrorStats unfittedReferenceErrors;
  std::vector<FrameResult> frames; ///< indexed by frame
  double correspondenceSeconds = 0.0;
  double totalSeconds = 0.0;
};

struct SequenceCallbacks
{
  /// Fraction done in [0, 1] and a short message.
  std::function<void(double, const std::string&)> progress;
  /// Polled often; true aborts with FitCancelled.
  std::function<bool()> cancelled;
};

/// The order frames are fitted in: the reference frame, then the later frames
/// ascending, then the earlier frames descending.
std::vector<int> fitOrder(int referenceFrame, int frameCount);

/// The sequence fit one frame at a time, for callers that bring the frames
/// themselves (a VTK pipeline delivers one time step per pass): construct it
/// with the reference frame, then call fitFrame for every frame in
/// frameOrder(). Each frame warm-starts from its neighbour towards the
/// reference frame, which must therefore be fitted before it.
class SequenceFit
{
public:
  /// Validates everything and computes the correspondences. Throws
  /// std::invalid_argument for bad input. `frameNames` (optional, one per
  /// frame) are shown beside the frame index in error messages. Vertices
  /// that no triangle uses are dropped (SequenceResult::unreferencedVertices);
  /// results stay indexed by the frames' own vertices.
  SequenceFit(const MedialMesh& reference, const TriangleSurface& referenceSurface,
    int referenceFrame, int frameCount, const FitParameters& parameters,
    std::vector<std::string> frameNames = {});
  ~SequenceFit();

  /// fitOrder(reference frame, frame count).
  std::vector<int> frameOrder() const;

  /// Fits frame k (its surface must have the reference frame's vertex count
  /// and triangles; the error names the frame). `cancelled` is polled every
  /// iteration (FitCancelled).
  const FrameResult& fitFrame(int k, const TriangleSurface& surface,
    const std::function<bool()>& cancelled = {});

  /// Fits frame k from the given spheres (e.g. its own fit before a
  /// refinement, or a start independent of the other frames), with the
  /// footprints of that start; no other frame need be fitted first.
  const FrameResult& fitFrameFrom(int k, const TriangleSurface& surface,
    const std::vector<Vec3>& centers, const std::vector<double>& radii,
    const std::function<bool()>& cancelled = {});

  /// Records the given spheres as frame k's result without fitting them:
  /// their footprints and errors are measured, no iteration runs (rounds 0,
  /// notRefitted set), and the energy reported is `energy` (the previous
  /// fit's). The refinement keeps a frame within its target so, its previous
  /// fit with the new spheres on their edges: the same envelope, so the same
  /// errors.
  const FrameResult& keepFrameAsIs(int k, const TriangleSurface& surface,
    const std::vector<Vec3>& centers, const std::vector<double>& radii, double energy);

  /// Fits frame k from the reference medial mesh carried to it by the
  /// surface's motion (FrameStart::Transferred), whatever the other frames:
  /// the start of a segment of the chain that does not wait for the frames
  /// between it and the reference frame. The frames after it (away from the
  /// reference frame) then chain from it with fitFrame.
  const FrameResult& fitFrameIndependently(int k, const TriangleSurface& surface,
    const std::function<bool()>& cancelled = {});

  bool isFitted(int k) const { return result_.frames.at(k).frame >= 0; }
  const SequenceResult& result() const { return result_; }
  SequenceResult takeResult() { return std::move(result_); }

private:
  /// "frame k", or "frame k (name)" with frame names.
  std::string frameName(int k) const;
  /// Frame k's surface against the reference frame's (counts, triangles,
  /// finite); throws std::invalid_argument naming the frame.
  void checkFrame(int k, const TriangleSurface& surface) const;
  /// checkFrame, and that the given spheres are the reference medial mesh's
  /// (`what` names them in the error: "the start", "the spheres kept").
  void checkGivenSpheres(int k, const TriangleSurface& surface, const std::vector<Vec3>& centers,
    const std::vector<double>& radii, const std::string& what) const;
  /// The footprints of the given spheres themselves (rotations the identity,
  /// so u = n), by `rule`.
  std::vector<Correspondence> footprintsOf(const std::vector<Vec3>& vertices,
    const std::vector<Vec3>& centers, const std::vector<double>& radii,
    CorrespondenceRule rule) const;
  /// The frame's referenced vertices (the fit's vertices), in `storage`
  /// when some vertex is dropped.
  const std::vector<Vec3>& fittedVertices(
    const TriangleSurface& surface, std::vector<Vec3>& storage) const;
  /// Per fitted vertex -> per frame vertex (`unreferenced` for the others).
  template <typename T>
  std::vector<T> onFrameVertices(const std::vector<T>& fitted, const T& unreferenced) const;
  /// The fit of frame k from its neighbour's side; `out` gets the start
  /// taken and whether it is the other start (otherStartTaken).
  FrameFit fitFromNeighbour(int k, const std::vector<Vec3>& vertices,
    const std::function<bool()>& cancelled, FrameResult& out);
  const FrameResult& record(int k, const std::vector<Vec3>& vertices, FrameFit fit, FrameResult out);

  std::vector<std::string> frameNames_;
  MedialMesh reference_;
  FitParameters parameters_;
  std::size_t vertexCount_ = 0;
  /// The referenced vertices' indices when some vertex is unreferenced, else
  /// empty (every vertex is fitted). Everything below is over fitted vertices.
  std::vector<int> referenced_;
  std::vector<Vec3> referenceVertices_;
  std::vector<Triangle> referenceTriangles_;
  std::vector<Correspondence> correspondences_;
  std::vector<int> hints_;
  std::unique_ptr<FrameFitter> fitter_;
  /// The footprints of the last fitted frame and of the reference frame's
  /// fit: the warm starts of their neighbours.
  int lastFrame_ = -1;
  std::vector<Vec3> lastVertices_;
  std::vector<Correspondence> lastCorrespondences_, referenceFitCorrespondences_;
  SequenceResult result_;
};

/// Fits the whole sequence with a SequenceFit. Throws std::invalid_argument
/// for bad input (the message names the frame), FitCancelled when cancelled.
SequenceResult fitSequence(const FrameSource& frames, const MedialMesh& reference,
  int referenceFrame, const FitParameters& parameters, const SequenceCallbacks& callbacks = {});

/// A frame's fitted medial mesh: the reference connectivity with its spheres.
MedialMesh fittedMedialMesh(const MedialMesh& reference, const FrameResult& frame);
} // namespace dmat
