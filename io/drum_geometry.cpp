#include "io/drum_geometry.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>

#include "engine/units.hpp"
#include "io/atomic_file.hpp"
#include "io/vtk_lock.hpp"

namespace repose {

namespace {

constexpr int kSegments = 96;  // a 1 % chord error at most: the wall looks round at any zoom a run needs

vtkNew<vtkDoubleArray> field(const char* name, double value) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->InsertNextValue(value);
    return a;
}

}  // namespace

void write_drum_vtp(const DrumGeometry& drum, const std::string& path) {
    std::lock_guard<std::mutex> vtk(vtk_mutex());
    vtkNew<vtkPoints> points;
    for (int ring = 0; ring < 2; ++ring)
        for (int k = 0; k < kSegments; ++k) {
            const double a = 2 * kPi * k / kSegments;
            points->InsertNextPoint(drum.radius_m * std::cos(a), drum.radius_m * std::sin(a), ring * drum.length_m);
        }
    vtkNew<vtkCellArray> polys;  // the wall's quads, then the caps
    for (int k = 0; k < kSegments; ++k) {
        const vtkIdType next = (k + 1) % kSegments;
        const vtkIdType quad[4] = {k, next, kSegments + next, kSegments + k};
        polys->InsertNextCell(4, quad);
    }
    for (int ring = 0; ring < 2; ++ring) {
        if (!(ring == 0 ? drum.cap_at_0 : drum.cap_at_length)) continue;
        polys->InsertNextCell(kSegments);
        for (int k = 0; k < kSegments; ++k) polys->InsertCellPoint(ring * kSegments + k);
    }
    vtkNew<vtkPolyData> poly;
    poly->SetPoints(points);
    poly->SetPolys(polys);
    poly->GetFieldData()->AddArray(field("drum_radius_m", drum.radius_m));
    poly->GetFieldData()->AddArray(field("drum_length_m", drum.length_m));
    const std::string tmp = temporary_path_for(path);
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(poly);
    if (writer->Write() != 1) {
        std::remove(tmp.c_str());
        throw std::runtime_error(path + ": cannot write the drum's geometry");
    }
    commit_temporary(tmp, path);
}

}  // namespace repose
