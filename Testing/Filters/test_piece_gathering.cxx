// dmat_vtk::joinPieces (Filters/dmatPieceGathering.h): a surface cut into
// pieces the way Redistribute DataSet cuts it (points renumbered in each
// piece, boundary points and cells on several pieces, cells in any order)
// joins back into exactly the unsplit surface, and pieces that cannot be
// matched are refused with the reason.
#include "dmatPieceGathering.h"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCellData.h>
#include <vtkIdTypeArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <vector>

namespace
{
using Pieces = std::vector<vtkSmartPointer<vtkPolyData>>;

vtkSmartPointer<vtkPolyData> sphere()
{
  vtkNew<vtkSphereSource> source;
  source->SetThetaResolution(17);
  source->SetPhiResolution(11);
  source->Update();
  vtkSmartPointer<vtkPolyData> surface = source->GetOutput();
  return surface;
}

std::vector<std::vector<vtkIdType>> polygonsOf(vtkPolyData* surface)
{
  std::vector<std::vector<vtkIdType>> result;
  auto it = vtk::TakeSmartPointer(surface->GetPolys()->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType size = 0;
    const vtkIdType* ids = nullptr;
    it->GetCurrentCell(size, ids);
    result.emplace_back(ids, ids + size);
  }
  return result;
}

/// The surface cut by its cells' centroid height into `count` slabs. A cell
/// whose points reach into the next slab is on both pieces (as a cell
/// assigned to every region it touches); each piece numbers its points in a
/// shuffled order and lists its cells backwards.
Pieces cut(vtkPolyData* surface, int count, bool withCellIds, unsigned seed)
{
  std::mt19937 random(seed);
  const std::vector<std::vector<vtkIdType>> polygons = polygonsOf(surface);
  double bounds[6];
  surface->GetBounds(bounds);
  const auto slabOf = [&](double z) {
    const int k = static_cast<int>((z - bounds[4]) / (bounds[5] - bounds[4]) * count);
    return std::clamp(k, 0, count - 1);
  };
  Pieces pieces;
  for (int k = 0; k < count; ++k)
  {
    std::vector<vtkIdType> cells;
    for (std::size_t c = 0; c < polygons.size(); ++c)
    {
      int low = count, high = -1;
      for (vtkIdType p : polygons[c])
      {
        const int slab = slabOf(surface->GetPoint(p)[2]);
        low = std::min(low, slab);
        high = std::max(high, slab);
      }
      if (k >= low && k <= high)
      {
        cells.push_back(static_cast<vtkIdType>(c));
      }
    }
    std::reverse(cells.begin(), cells.end());
    std::vector<vtkIdType> used;
    for (vtkIdType c : cells)
    {
      used.insert(used.end(), polygons[c].begin(), polygons[c].end());
    }
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    std::shuffle(used.begin(), used.end(), random);
    std::map<vtkIdType, vtkIdType> local;
    auto piece = vtkSmartPointer<vtkPolyData>::New();
    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetDataType(surface->GetPoints()->GetDataType());
    auto pointIds = vtkSmartPointer<vtkIdTypeArray>::New();
    for (vtkIdType global : used)
    {
      local[global] = points->InsertNextPoint(surface->GetPoint(global));
      pointIds->InsertNextValue(global);
    }
    piece->SetPoints(points);
    piece->GetPointData()->SetGlobalIds(pointIds);
    auto polys = vtkSmartPointer<vtkCellArray>::New();
    auto cellIds = vtkSmartPointer<vtkIdTypeArray>::New();
    for (vtkIdType c : cells)
    {
      std::vector<vtkIdType> ids;
      for (vtkIdType p : polygons[c])
      {
        ids.push_back(local[p]);
      }
      polys->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
      cellIds->InsertNextValue(c);
    }
    piece->SetPolys(polys);
    if (withCellIds)
    {
      piece->GetCellData()->SetGlobalIds(cellIds);
    }
    pieces.push_back(piece);
  }
  return pieces;
}

std::vector<vtkIdType> rotatedToSmallest(std::vector<vtkIdType> ids)
{
  std::rotate(ids.begin(), std::min_element(ids.begin(), ids.end()), ids.end());
  return ids;
}
} // namespace

TEST(PieceGathering, PiecesWithCellIdsJoinIntoTheUnsplitSurfaceExactly)
{
  vtkSmartPointer<vtkPolyData> surface = sphere();
  for (int count : {1, 2, 3, 5})
  {
    Pieces pieces = cut(surface, count, true, 7u + static_cast<unsigned>(count));
    pieces.insert(pieces.begin() + 1, nullptr); // a rank with nothing
    pieces.push_back(vtkSmartPointer<vtkPolyData>::New()); // and an empty piece
    vtkIdType held = 0;
    for (const auto& piece : pieces)
    {
      held += piece ? piece->GetNumberOfPoints() : 0;
    }
    if (count > 1)
    {
      EXPECT_GT(held, surface->GetNumberOfPoints()) << "the pieces share their boundary points";
    }
    std::string error;
    vtkSmartPointer<vtkPolyData> whole = dmat_vtk::joinPieces(pieces, error);
    ASSERT_TRUE(whole) << error;
    ASSERT_EQ(whole->GetNumberOfPoints(), surface->GetNumberOfPoints());
    EXPECT_EQ(whole->GetPoints()->GetDataType(), surface->GetPoints()->GetDataType());
    for (vtkIdType i = 0; i < surface->GetNumberOfPoints(); ++i)
    {
      double a[3], b[3];
      surface->GetPoint(i, a);
      whole->GetPoint(i, b);
      EXPECT_TRUE(a[0] == b[0] && a[1] == b[1] && a[2] == b[2]) << "point " << i;
    }
    EXPECT_EQ(polygonsOf(whole), polygonsOf(surface)) << count << " pieces";
  }
}

TEST(PieceGathering, WithoutCellIdsEveryPolygonIsThereOnceWithItsOrientation)
{
  vtkSmartPointer<vtkPolyData> surface = sphere();
  std::string error;
  vtkSmartPointer<vtkPolyData> whole = dmat_vtk::joinPieces(cut(surface, 4, false, 3u), error);
  ASSERT_TRUE(whole) << error;
  std::vector<std::vector<vtkIdType>> expected, joined;
  for (const auto& polygon : polygonsOf(surface))
  {
    expected.push_back(rotatedToSmallest(polygon));
  }
  for (const auto& polygon : polygonsOf(whole))
  {
    joined.push_back(rotatedToSmallest(polygon));
  }
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(joined, expected) << "each polygon once, oriented as given, in a fixed order";
  // The order depends on the polygons only, not on how they were cut.
  vtkSmartPointer<vtkPolyData> again = dmat_vtk::joinPieces(cut(surface, 2, false, 11u), error);
  ASSERT_TRUE(again) << error;
  EXPECT_EQ(polygonsOf(again), polygonsOf(whole));
}

TEST(PieceGathering, PiecesThatCannotBeMatchedAreRefusedWithTheReason)
{
  vtkSmartPointer<vtkPolyData> surface = sphere();
  std::string error;
  {
    Pieces pieces = cut(surface, 2, true, 1u);
    pieces[1]->GetPointData()->SetGlobalIds(nullptr);
    EXPECT_FALSE(dmat_vtk::joinPieces(pieces, error));
    EXPECT_NE(error.find("the piece of rank 1 has no global point ids"), std::string::npos) << error;
    EXPECT_NE(error.find("Generate Global Ids"), std::string::npos) << error;
  }
  {
    Pieces pieces = cut(surface, 3, true, 2u);
    pieces.erase(pieces.begin() + 1); // a slab's points on no piece
    EXPECT_FALSE(dmat_vtk::joinPieces(pieces, error));
    EXPECT_NE(error.find("are on no rank's piece"), std::string::npos) << error;
  }
  {
    Pieces pieces = cut(surface, 2, true, 3u);
    // A boundary point of piece 1, moved: the ids no longer number one surface.
    vtkIdTypeArray* ids = vtkIdTypeArray::SafeDownCast(pieces[1]->GetPointData()->GetGlobalIds());
    const std::vector<long long> first = dmat_vtk::globalPointIds(pieces[0]);
    vtkIdType moved = -1;
    for (vtkIdType i = 0; i < ids->GetNumberOfTuples() && moved < 0; ++i)
    {
      if (std::find(first.begin(), first.end(), ids->GetValue(i)) != first.end())
      {
        moved = i;
      }
    }
    ASSERT_GE(moved, 0);
    double x[3];
    pieces[1]->GetPoint(moved, x);
    x[0] += 1e-3;
    pieces[1]->GetPoints()->SetPoint(moved, x);
    EXPECT_FALSE(dmat_vtk::joinPieces(pieces, error));
    EXPECT_NE(error.find("is at two positions"), std::string::npos) << error;
  }
  {
    Pieces pieces = cut(surface, 2, true, 4u);
    vtkIdTypeArray* ids = vtkIdTypeArray::SafeDownCast(pieces[0]->GetPointData()->GetGlobalIds());
    ids->SetValue(0, -3);
    EXPECT_FALSE(dmat_vtk::joinPieces(pieces, error));
    EXPECT_NE(error.find("negative global point id (-3)"), std::string::npos) << error;
  }
  EXPECT_FALSE(dmat_vtk::joinPieces(Pieces{nullptr, nullptr}, error));
  EXPECT_NE(error.find("no rank holds a point"), std::string::npos) << error;
}
