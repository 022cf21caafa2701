#include "image.hpp"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace repose {

std::string encode_png(const Image& image) {
    vtkNew<vtkImageData> data;
    data->SetDimensions(image.width, image.height, 1);
    data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
    auto* dst = static_cast<std::uint8_t*>(data->GetScalarPointer());
    const std::size_t row = std::size_t(image.width) * 3;
    for (int y = 0; y < image.height; ++y)  // VTK images start at the bottom row
        std::copy_n(&image.rgb[std::size_t(image.height - 1 - y) * row], row, dst + std::size_t(y) * row);
    vtkNew<vtkPNGWriter> writer;
    writer->SetInputData(data);
    writer->SetCompressionLevel(3);  // most of the size gain of 9, a fraction of the time
    writer->WriteToMemoryOn();
    writer->Write();
    vtkUnsignedCharArray* bytes = writer->GetResult();
    return std::string(reinterpret_cast<const char*>(bytes->GetPointer(0)), std::size_t(bytes->GetNumberOfValues()));
}

void write_png(const Image& image, const std::string& path) { write_file_atomic(path, encode_png(image)); }

Image read_png(const std::string& path) {
    if (!std::filesystem::is_regular_file(path)) throw std::runtime_error(path + ": no such image");
    vtkNew<vtkPNGReader> reader;
    if (!reader->CanReadFile(path.c_str())) throw std::runtime_error(path + ": not a PNG file");
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkImageData* data = reader->GetOutput();
    int dims[3];
    data->GetDimensions(dims);
    const int comps = data->GetNumberOfScalarComponents();
    if (data->GetScalarType() != VTK_UNSIGNED_CHAR || comps < 3)
        throw std::runtime_error(path + ": expected an 8-bit RGB PNG");
    Image out{dims[0], dims[1], std::vector<std::uint8_t>(std::size_t(dims[0]) * dims[1] * 3)};
    auto* src = static_cast<const std::uint8_t*>(data->GetScalarPointer());
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x)
            std::copy_n(src + (std::size_t(out.height - 1 - y) * out.width + x) * comps, 3, out.pixel(x, y));
    return out;
}

ImageDifference compare_images(const Image& a, const Image& b, int pixel_threshold) {
    ImageDifference d;
    if (a.width != b.width || a.height != b.height) return d;
    d.same_size = true;
    d.amplified = {a.width, a.height, std::vector<std::uint8_t>(a.rgb.size())};
    double sum = 0;
    int worst = 0, bad = 0;
    for (std::size_t p = 0; p < a.rgb.size(); p += 3) {
        int m = 0;
        for (int c = 0; c < 3; ++c) {
            int diff = std::abs(int(a.rgb[p + c]) - int(b.rgb[p + c]));
            m = std::max(m, diff);
            d.amplified.rgb[p + c] = std::uint8_t(std::min(255, diff * 8));
        }
        sum += m;
        worst = std::max(worst, m);
        bad += m > pixel_threshold;
    }
    const double n = double(a.rgb.size() / 3);
    d.bad_pixels = bad;
    d.bad_fraction = n > 0 ? bad / n : 0;
    d.mean_abs = n > 0 ? sum / n : 0;
    d.max_abs = worst;
    return d;
}

}  // namespace repose
