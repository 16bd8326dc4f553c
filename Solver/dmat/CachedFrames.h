#pragma once
// A FrameSource that keeps the surfaces it has loaded. Every pass over the
// sequence (the fit, each placement round's and refinement's refit, the
// automatic reference frame's extents) loads every frame; over files, each
// load parses the frame again (dmat-fit on horse-gallop read its 48 OBJ
// files three times).
#include "dmat/SequenceFitter.h"

#include <cstddef>

namespace dmat
{
/// Bytes a surface takes in memory (its vertex and triangle arrays).
std::size_t surfaceBytes(const TriangleSurface& surface);

/// `source` with its surfaces kept after their first load while they fit in
/// `budgetBytes` together (frames past the budget are loaded again each
/// time). The same surfaces as `source`, and the same errors: a load that
/// throws keeps nothing. Safe to call from several threads; `source.load` is
/// called outside the cache's lock, so a caller that serialises its own
/// loads still does.
FrameSource cachedFrames(FrameSource source, std::size_t budgetBytes);
} // namespace dmat
