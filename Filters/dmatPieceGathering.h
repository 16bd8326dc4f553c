#ifndef dmatPieceGathering_h
#define dmatPieceGathering_h
// A surface split into pieces over ParaView's MPI ranks (a distributed
// reader, Redistribute DataSet) made whole again on the first rank, where the
// fit and the medial axis transform need every vertex. The pieces are joined
// by their global point ids (the points' indices in the whole surface: the
// fit's vertex order, which must be the same in every frame however the
// pieces change) and their cells are put in global cell id order, so that the
// whole surface is the one a single process reads. Points a piece shares with
// another (its boundary, ghost cells) are merged by id.

#include <vtkSmartPointer.h>

#include <string>
#include <vector>

class vtkDataObject;
class vtkMultiProcessController;
class vtkPolyData;

namespace dmat_vtk
{
/// Collective over `controller`'s ranks: whether a rank after the first holds
/// points of `input` (`piece` is the rank's piece number). False with one
/// process or no controller (no communication then).
bool isSplitOverRanks(vtkMultiProcessController* controller, int piece, vtkDataObject* input);

/// The pieces joined into one surface: point k of the result is the point
/// whose global id is k, its polygons those of the pieces (each once) in
/// global cell id order (without cell ids, in an order fixed by their point
/// ids). nullptr and `error` when a piece has no global point ids, an id is
/// negative or on no piece, two pieces put one id at different positions, or
/// two polygons have one cell id and different points. Empty pieces and
/// nullptr entries are skipped; `pieces[r]` is rank r's (for the messages).
vtkSmartPointer<vtkPolyData> joinPieces(
  const std::vector<vtkSmartPointer<vtkPolyData>>& pieces, std::string& error);

/// Collective: every rank sends its piece (nullptr: nothing) to the first;
/// there the pieces are joined (joinPieces). The whole surface on rank 0
/// (nullptr and `error` when it cannot be joined), nullptr elsewhere.
vtkSmartPointer<vtkPolyData> gatherWholeSurface(
  vtkMultiProcessController* controller, vtkPolyData* piece, std::string& error);

/// The point ids a piece's points have in the whole surface (its point
/// data's GlobalIds), or nullptr-equivalent empty when it has none.
std::vector<long long> globalPointIds(vtkPolyData* piece);
} // namespace dmat_vtk

#endif
