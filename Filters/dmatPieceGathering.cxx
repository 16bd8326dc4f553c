#include "dmatPieceGathering.h"

#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCellData.h>
#include <vtkCommunicator.h>
#include <vtkDataArray.h>
#include <vtkDataSet.h>
#include <vtkIdTypeArray.h>
#include <vtkMultiProcessController.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace dmat_vtk
{
namespace
{
/// One polygon of a piece, its points by global id.
struct GlobalPolygon
{
  long long key = 0;           ///< its global cell id (or its index without ids)
  std::vector<long long> ids;  ///< its points' global ids, in the piece's order
};

/// The polygon's ids rotated to start at the smallest, orientation kept: one
/// key for the copies of a polygon that two pieces hold (ghost cells).
std::vector<long long> canonicalRotation(const std::vector<long long>& ids)
{
  const auto first = std::min_element(ids.begin(), ids.end());
  std::vector<long long> rotated(first, ids.end());
  rotated.insert(rotated.end(), ids.begin(), first);
  return rotated;
}

std::string rankName(std::size_t rank)
{
  return "the piece of rank " + std::to_string(rank);
}

/// The polygons' global cell ids (the cell data's GlobalIds, which count the
/// vertices and lines first), empty when the piece has none.
std::vector<long long> polygonCellIds(vtkPolyData* piece)
{
  vtkDataArray* ids = piece->GetCellData()->GetGlobalIds();
  if (!ids || ids->GetNumberOfTuples() != piece->GetNumberOfCells())
  {
    return {};
  }
  const vtkIdType offset = piece->GetNumberOfVerts() + piece->GetNumberOfLines();
  std::vector<long long> result(static_cast<std::size_t>(piece->GetNumberOfPolys()));
  for (std::size_t c = 0; c < result.size(); ++c)
  {
    result[c] = static_cast<long long>(ids->GetComponent(offset + static_cast<vtkIdType>(c), 0));
  }
  return result;
}
} // namespace

std::vector<long long> globalPointIds(vtkPolyData* piece)
{
  vtkDataArray* ids = piece ? piece->GetPointData()->GetGlobalIds() : nullptr;
  if (!ids || ids->GetNumberOfTuples() != piece->GetNumberOfPoints())
  {
    return {};
  }
  std::vector<long long> result(static_cast<std::size_t>(ids->GetNumberOfTuples()));
  for (std::size_t i = 0; i < result.size(); ++i)
  {
    result[i] = static_cast<long long>(ids->GetComponent(static_cast<vtkIdType>(i), 0));
  }
  return result;
}

bool isSplitOverRanks(vtkMultiProcessController* controller, int piece, vtkDataObject* input)
{
  if (!controller || controller->GetNumberOfProcesses() < 2)
  {
    return false;
  }
  const double mine =
    piece > 0 && input ? static_cast<double>(input->GetNumberOfElements(vtkDataObject::POINT)) : 0.0;
  double elsewhere = 0.0;
  controller->AllReduce(&mine, &elsewhere, 1, vtkCommunicator::MAX_OP);
  return elsewhere > 0.0;
}

vtkSmartPointer<vtkPolyData> joinPieces(
  const std::vector<vtkSmartPointer<vtkPolyData>>& pieces, std::string& error)
{
  error.clear();
  // Every piece's global point ids; the whole surface has max + 1 points.
  std::vector<std::vector<long long>> pointIds(pieces.size());
  long long count = 0;
  bool cellIdsEverywhere = true;
  int pointType = VTK_DOUBLE;
  bool typeSet = false;
  for (std::size_t r = 0; r < pieces.size(); ++r)
  {
    vtkPolyData* piece = pieces[r];
    if (!piece || piece->GetNumberOfPoints() == 0)
    {
      continue;
    }
    pointIds[r] = globalPointIds(piece);
    if (pointIds[r].empty())
    {
      error = rankName(r) + " has no global point ids (its point data's GlobalIds): the pieces' "
        "points cannot be matched into one surface whose vertex order is the same in every "
        "frame. Give the whole surface its ids before it is split (Generate Global Ids on the "
        "unsplit surface, then Redistribute DataSet), or read it with a reader that gives them.";
      return nullptr;
    }
    for (long long id : pointIds[r])
    {
      if (id < 0)
      {
        error = rankName(r) + " has a negative global point id (" + std::to_string(id) + ")";
        return nullptr;
      }
      count = std::max(count, id + 1);
    }
    if (piece->GetNumberOfPolys() > 0 && polygonCellIds(piece).empty())
    {
      cellIdsEverywhere = false;
    }
    if (!typeSet)
    {
      pointType = piece->GetPoints()->GetDataType();
      typeSet = true;
    }
  }
  if (count == 0)
  {
    error = "no rank holds a point of the surface";
    return nullptr;
  }
  std::vector<std::array<double, 3>> positions(static_cast<std::size_t>(count));
  std::vector<char> seen(static_cast<std::size_t>(count), 0);
  std::vector<GlobalPolygon> polygons;
  for (std::size_t r = 0; r < pieces.size(); ++r)
  {
    vtkPolyData* piece = pieces[r];
    if (pointIds[r].empty())
    {
      continue;
    }
    for (std::size_t i = 0; i < pointIds[r].size(); ++i)
    {
      const std::size_t id = static_cast<std::size_t>(pointIds[r][i]);
      std::array<double, 3> x;
      piece->GetPoint(static_cast<vtkIdType>(i), x.data());
      if (seen[id] && x != positions[id])
      {
        error = "global point id " + std::to_string(id) + " is at two positions (" + rankName(r) +
          " and an earlier piece): the ids do not number one surface";
        return nullptr;
      }
      positions[id] = x;
      seen[id] = 1;
    }
    const std::vector<long long> cellIds =
      cellIdsEverywhere ? polygonCellIds(piece) : std::vector<long long>{};
    auto it = vtk::TakeSmartPointer(piece->GetPolys()->NewIterator());
    std::size_t c = 0;
    for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell(), ++c)
    {
      vtkIdType size = 0;
      const vtkIdType* local = nullptr;
      it->GetCurrentCell(size, local);
      GlobalPolygon polygon;
      polygon.ids.reserve(static_cast<std::size_t>(size));
      for (vtkIdType k = 0; k < size; ++k)
      {
        polygon.ids.push_back(pointIds[r][static_cast<std::size_t>(local[k])]);
      }
      polygon.key = cellIdsEverywhere ? cellIds[c] : 0;
      polygons.push_back(std::move(polygon));
    }
  }
  const long long missing = std::count(seen.begin(), seen.end(), 0);
  if (missing > 0)
  {
    error = std::to_string(missing) + " of the global point ids 0 to " + std::to_string(count - 1) +
      " are on no rank's piece (the first: " +
      std::to_string(std::find(seen.begin(), seen.end(), 0) - seen.begin()) +
      "): the pieces do not make the whole surface (a point in no cell is lost when a surface is "
      "split)";
    return nullptr;
  }
  // Polygon order: the global cell ids (the order of the unsplit surface);
  // without them one fixed by the points, so that it is the same every frame.
  if (cellIdsEverywhere)
  {
    std::stable_sort(polygons.begin(), polygons.end(),
      [](const GlobalPolygon& a, const GlobalPolygon& b) { return a.key < b.key; });
  }
  else
  {
    for (GlobalPolygon& polygon : polygons)
    {
      polygon.ids = canonicalRotation(polygon.ids);
    }
    std::sort(polygons.begin(), polygons.end(),
      [](const GlobalPolygon& a, const GlobalPolygon& b) { return a.ids < b.ids; });
  }
  auto whole = vtkSmartPointer<vtkPolyData>::New();
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataType(pointType);
  points->SetNumberOfPoints(static_cast<vtkIdType>(count));
  for (std::size_t id = 0; id < positions.size(); ++id)
  {
    points->SetPoint(static_cast<vtkIdType>(id), positions[id].data());
  }
  whole->SetPoints(points);
  auto cells = vtkSmartPointer<vtkCellArray>::New();
  std::vector<vtkIdType> ids;
  for (std::size_t p = 0; p < polygons.size(); ++p)
  {
    const GlobalPolygon& polygon = polygons[p];
    if (p > 0)
    {
      const GlobalPolygon& previous = polygons[p - 1];
      const bool same = cellIdsEverywhere ? previous.key == polygon.key : previous.ids == polygon.ids;
      if (same)
      {
        // The same cell on two pieces (ghost cells, a cell assigned to every
        // region it touches): once in the whole surface.
        if (cellIdsEverywhere && canonicalRotation(previous.ids) != canonicalRotation(polygon.ids))
        {
          error = "global cell id " + std::to_string(polygon.key) +
            " is two different polygons: the ids do not number one surface";
          return nullptr;
        }
        continue;
      }
    }
    ids.assign(polygon.ids.begin(), polygon.ids.end());
    cells->InsertNextCell(static_cast<vtkIdType>(ids.size()), ids.data());
  }
  whole->SetPolys(cells);
  return whole;
}

vtkSmartPointer<vtkPolyData> gatherWholeSurface(
  vtkMultiProcessController* controller, vtkPolyData* piece, std::string& error)
{
  error.clear();
  // Only what the join reads travels: points, polygons and the ids.
  auto sent = vtkSmartPointer<vtkPolyData>::New();
  if (piece && piece->GetNumberOfPoints() > 0)
  {
    sent->SetPoints(piece->GetPoints());
    sent->SetPolys(piece->GetPolys());
    if (vtkDataArray* ids = piece->GetPointData()->GetGlobalIds())
    {
      sent->GetPointData()->SetGlobalIds(ids);
    }
    const std::vector<long long> cellIds = polygonCellIds(piece);
    if (!cellIds.empty())
    {
      auto array = vtkSmartPointer<vtkIdTypeArray>::New();
      array->SetName("GlobalCellIds");
      array->SetNumberOfTuples(static_cast<vtkIdType>(cellIds.size()));
      for (std::size_t c = 0; c < cellIds.size(); ++c)
      {
        array->SetValue(static_cast<vtkIdType>(c), static_cast<vtkIdType>(cellIds[c]));
      }
      sent->GetCellData()->SetGlobalIds(array);
    }
  }
  std::vector<vtkSmartPointer<vtkDataObject>> received;
  controller->Gather(sent, received, 0);
  if (controller->GetLocalProcessId() != 0)
  {
    return nullptr;
  }
  std::vector<vtkSmartPointer<vtkPolyData>> pieces;
  for (const vtkSmartPointer<vtkDataObject>& object : received)
  {
    pieces.emplace_back(vtkPolyData::SafeDownCast(object));
  }
  return joinPieces(pieces, error);
}
} // namespace dmat_vtk
