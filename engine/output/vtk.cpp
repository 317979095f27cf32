#include "slosh/vtk.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <system_error>

#include "slosh/output.hpp"

namespace slosh {

namespace fs = std::filesystem;

namespace {

void base64(std::string& out, const std::uint8_t* data, std::size_t n) {
    static const char kTable[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::size_t i = 0;
    for (; i + 2 < n; i += 3) {
        const std::uint32_t v = std::uint32_t(data[i]) << 16 | std::uint32_t(data[i + 1]) << 8 | data[i + 2];
        out += kTable[v >> 18 & 63];
        out += kTable[v >> 12 & 63];
        out += kTable[v >> 6 & 63];
        out += kTable[v & 63];
    }
    if (i < n) {
        std::uint32_t v = std::uint32_t(data[i]) << 16;
        if (i + 1 < n) v |= std::uint32_t(data[i + 1]) << 8;
        out += kTable[v >> 18 & 63];
        out += kTable[v >> 12 & 63];
        out += i + 1 < n ? kTable[v >> 6 & 63] : '=';
        out += '=';
    }
}

// One <DataArray> in the "binary" format: base64 of a UInt64 byte count and the raw
// little-endian values.
template <class T>
void data_array(std::string& out, const char* type, const std::string& name, int components, const std::vector<T>& v) {
    out += "        <DataArray type=\"";
    out += type;
    out += "\"";
    if (!name.empty()) out += " Name=\"" + name + "\"";
    out += " NumberOfComponents=\"" + std::to_string(components) + "\" format=\"binary\">\n          ";
    const std::uint64_t bytes = v.size() * sizeof(T);
    std::vector<std::uint8_t> raw(8 + bytes);
    std::memcpy(raw.data(), &bytes, 8);
    if (bytes) std::memcpy(raw.data() + 8, v.data(), bytes);
    base64(out, raw.data(), raw.size());
    out += "\n        </DataArray>\n";
}

std::vector<float> vec3s(const std::vector<float>& x, const std::vector<float>& y) {
    std::vector<float> out(x.size() * 3, 0.0f);
    for (std::size_t i = 0; i < x.size(); ++i) {
        out[3 * i] = x[i];
        out[3 * i + 1] = y[i];
    }
    return out;
}

std::string header(const char* type) {
    return std::string("<?xml version=\"1.0\"?>\n<VTKFile type=\"") + type +
           "\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
}

std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof(text), "%.9g", v);
    return text;
}

Result<bool> write_atomically(const fs::path& path, const std::string& text) {
    const fs::path tmp = fs::path(path.string() + ".tmp");
    {
        std::ofstream out(tmp, std::ios::binary);
        out.write(text.data(), std::streamsize(text.size()));
        if (!out) {
            std::error_code ec;
            fs::remove(tmp, ec);
            return Result<bool>::failure(ErrorKind::Io, path.string() + ": cannot write the file");
        }
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) return Result<bool>::failure(ErrorKind::Io, path.string() + ": cannot write the file (" + ec.message() + ")");
    return true;
}

// The grid's cell arrays, shared by both formats.
void grid_cell_data(std::string& x, const GridSnapshot& s) {
    x += "      <CellData Scalars=\"" + std::string(s.dye.empty() ? "pressure" : "dye0") + "\"" +
         (s.u.empty() ? "" : " Vectors=\"velocity\"") + ">\n";
    if (!s.u.empty()) {
        data_array(x, "Float32", "u", 1, s.u);
        data_array(x, "Float32", "v", 1, s.v);
        data_array(x, "Float32", "pressure", 1, s.pressure);
        data_array(x, "Float32", "velocity", 3, vec3s(s.u, s.v));
    }
    for (std::size_t l = 0; l < s.dye.size(); ++l) data_array(x, "Float32", "dye" + std::to_string(l), 1, s.dye[l]);
    x += "      </CellData>\n";
}

void particle_point_data(std::string& x, const ParticleSnapshot& s) {
    const std::size_t n = s.count;
    auto column = [&](int c) {
        std::vector<float> v(n);
        for (std::size_t i = 0; i < n; ++i) v[i] = s.rows[8 * i + std::size_t(c)];
        return v;
    };
    x += "      <PointData Scalars=\"mass\" Vectors=\"velocity\">\n";
    if (s.ids.size() == n) data_array(x, "UInt32", "id", 1, s.ids);
    data_array(x, "Float32", "velocity", 3, vec3s(column(2), column(3)));
    if (s.acceleration.size() == 2 * n) {
        std::vector<float> ax(n), ay(n);
        for (std::size_t i = 0; i < n; ++i) {
            ax[i] = s.acceleration[2 * i];
            ay[i] = s.acceleration[2 * i + 1];
        }
        data_array(x, "Float32", "acceleration", 3, vec3s(ax, ay));
    }
    data_array(x, "Float32", "mass", 1, column(4));
    std::vector<std::int32_t> fluid(n);
    for (std::size_t i = 0; i < n; ++i) fluid[i] = std::int32_t(s.rows[8 * i + 5]);
    data_array(x, "Int32", "fluid", 1, fluid);
    data_array(x, "Float32", "density", 1, column(6));
    data_array(x, "Float32", "pressure", 1, column(7));
    x += "      </PointData>\n";
}

}  // namespace

Result<bool> write_vtk_grid(const fs::path& path, const GridSnapshot& s, float h, VtkFormat format) {
    const int nx = s.width + 2, ny = s.height + 2;   // cells, border ring included
    std::string x;
    if (format == VtkFormat::ImageAndPoly) {
        const std::string extent = "0 " + std::to_string(nx) + " 0 " + std::to_string(ny) + " 0 0";
        x += header("ImageData");
        x += "  <ImageData WholeExtent=\"" + extent + "\" Origin=\"" + number(-h) + " " + number(-h) + " 0\" Spacing=\"" +
             number(h) + " " + number(h) + " " + number(h) + "\">\n";
        x += "    <Piece Extent=\"" + extent + "\">\n";
        x += "      <PointData>\n      </PointData>\n";
        grid_cell_data(x, s);
        x += "    </Piece>\n  </ImageData>\n</VTKFile>\n";
    } else {
        const std::size_t px = std::size_t(nx) + 1, py = std::size_t(ny) + 1, cells = std::size_t(nx) * std::size_t(ny);
        std::vector<float> points;
        points.reserve(px * py * 3);
        for (std::size_t j = 0; j < py; ++j)
            for (std::size_t i = 0; i < px; ++i) points.insert(points.end(), {(float(i) - 1.0f) * h, (float(j) - 1.0f) * h, 0.0f});
        std::vector<std::int64_t> connectivity, offsets;
        connectivity.reserve(cells * 4);
        for (std::size_t j = 0; j < std::size_t(ny); ++j)
            for (std::size_t i = 0; i < std::size_t(nx); ++i) {
                const auto p = std::int64_t(i + px * j);
                // VTK_QUAD, counter-clockwise: (i, j), (i+1, j), (i+1, j+1), (i, j+1)
                connectivity.insert(connectivity.end(), {p, p + 1, p + std::int64_t(px) + 1, p + std::int64_t(px)});
                offsets.push_back(std::int64_t(connectivity.size()));
            }
        const std::vector<std::uint8_t> types(cells, 9);   // VTK_QUAD
        x += header("UnstructuredGrid");
        x += "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"" + std::to_string(px * py) + "\" NumberOfCells=\"" +
             std::to_string(cells) + "\">\n      <Points>\n";
        data_array(x, "Float32", "", 3, points);
        x += "      </Points>\n      <Cells>\n";
        data_array(x, "Int64", "connectivity", 1, connectivity);
        data_array(x, "Int64", "offsets", 1, offsets);
        data_array(x, "UInt8", "types", 1, types);
        x += "      </Cells>\n";
        grid_cell_data(x, s);
        x += "    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
    }
    return write_atomically(path, x);
}

Result<bool> write_vtk_particles(const fs::path& path, const ParticleSnapshot& s, VtkFormat format) {
    const std::size_t n = s.count;
    std::vector<float> points(3 * n, 0.0f);
    for (std::size_t i = 0; i < n; ++i) {
        points[3 * i] = s.rows[8 * i];
        points[3 * i + 1] = s.rows[8 * i + 1];
    }
    std::vector<std::int64_t> connectivity(n), offsets(n);
    for (std::size_t i = 0; i < n; ++i) {
        connectivity[i] = std::int64_t(i);
        offsets[i] = std::int64_t(i + 1);
    }
    const bool poly = format == VtkFormat::ImageAndPoly;
    std::string x = header(poly ? "PolyData" : "UnstructuredGrid");
    x += poly ? "  <PolyData>\n    <Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfVerts=\"" + std::to_string(n) +
                    "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
              : "  <UnstructuredGrid>\n    <Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfCells=\"" +
                    std::to_string(n) + "\">\n";
    particle_point_data(x, s);
    x += "      <Points>\n";
    data_array(x, "Float32", "", 3, points);
    x += "      </Points>\n";
    x += poly ? "      <Verts>\n" : "      <Cells>\n";
    data_array(x, "Int64", "connectivity", 1, connectivity);
    data_array(x, "Int64", "offsets", 1, offsets);
    if (!poly) data_array(x, "UInt8", "types", 1, std::vector<std::uint8_t>(n, 1));   // VTK_VERTEX
    x += poly ? "      </Verts>\n    </Piece>\n  </PolyData>\n</VTKFile>\n"
              : "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
    return write_atomically(path, x);
}

VtkSeries::VtkSeries(fs::path dir, VtkFormat format, bool overwrite)
    : dir_(std::move(dir)), format_(format), overwrite_(overwrite) {}

Result<bool> VtkSeries::prepare() {
    if (prepared_) return true;
    if (auto r = prepare_output_dir(dir_, overwrite_); !r) return r;
    prepared_ = true;
    return true;
}

Result<bool> VtkSeries::add(std::vector<Entry>& series, const std::string& pvd, const std::string& file,
                            double time, const std::function<Result<bool>(const fs::path&)>& write) {
    if (auto r = prepare(); !r) return r;
    if (auto r = write(dir_ / file); !r) return r;
    series.push_back({time, file});
    std::string x = header("Collection");
    x += "  <Collection>\n";
    for (const Entry& e : series) x += "    <DataSet timestep=\"" + number(e.time) + "\" part=\"0\" file=\"" + e.file + "\"/>\n";
    x += "  </Collection>\n</VTKFile>\n";
    return write_atomically(dir_ / pvd, x);
}

std::string VtkSeries::file_name(const char* stem, int frame, const char* ext) const {
    char name[64];
    std::snprintf(name, sizeof(name), "%s_%05d.%s", stem, frame, format_ == VtkFormat::Unstructured ? "vtu" : ext);
    return name;
}

Result<bool> VtkSeries::add_grid(int frame, double time, const GridSnapshot& s, float cell_size) {
    return add(grid_, "grid.pvd", file_name("grid", frame, "vti"), time,
               [&](const fs::path& path) { return write_vtk_grid(path, s, cell_size, format_); });
}

Result<bool> VtkSeries::add_particles(int frame, double time, const ParticleSnapshot& s) {
    return add(particles_, "particles.pvd", file_name("particles", frame, "vtp"), time,
               [&](const fs::path& path) { return write_vtk_particles(path, s, format_); });
}

}  // namespace slosh
