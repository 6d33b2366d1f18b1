/* Point cloud file readers (PLY, PCD, XYZ): small strict parsers, no third-party code. */
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include <Eigen/Geometry>

#include <libqhull_r/qhull_ra.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/validity/Mesh.h"

namespace ompl_grasp
{
    namespace
    {
        std::string lower(std::string s)
        {
            std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
            return s;
        }

        std::vector<std::string> words(const std::string &line)
        {
            std::istringstream is(line);
            std::vector<std::string> out;
            std::string w;
            while (is >> w)
                out.push_back(w);
            return out;
        }

        /// Reads one number in C locale; false if \a s is not entirely a number.
        bool parseDouble(const std::string &s, double &v)
        {
            std::istringstream is(s);
            is.imbue(std::locale::classic());
            is >> v;
            return !is.fail() && (is >> std::ws).eof();
        }

        /// A scalar type of PLY or PCD: its size in bytes and how to read it.
        enum class Scalar
        {
            I8,
            U8,
            I16,
            U16,
            I32,
            U32,
            F32,
            F64
        };

        std::size_t scalarSize(Scalar s)
        {
            switch (s)
            {
                case Scalar::I8:
                case Scalar::U8:
                    return 1;
                case Scalar::I16:
                case Scalar::U16:
                    return 2;
                case Scalar::I32:
                case Scalar::U32:
                case Scalar::F32:
                    return 4;
                case Scalar::F64:
                    return 8;
            }
            return 0;
        }

        /// Little-endian value at \a p (the machines we build for are little-endian; memcpy avoids aliasing).
        double readScalar(const char *p, Scalar s)
        {
            switch (s)
            {
                case Scalar::I8:
                    return static_cast<double>(static_cast<std::int8_t>(*p));
                case Scalar::U8:
                    return static_cast<double>(static_cast<std::uint8_t>(*p));
                case Scalar::I16:
                {
                    std::int16_t v;
                    std::memcpy(&v, p, 2);
                    return v;
                }
                case Scalar::U16:
                {
                    std::uint16_t v;
                    std::memcpy(&v, p, 2);
                    return v;
                }
                case Scalar::I32:
                {
                    std::int32_t v;
                    std::memcpy(&v, p, 4);
                    return v;
                }
                case Scalar::U32:
                {
                    std::uint32_t v;
                    std::memcpy(&v, p, 4);
                    return v;
                }
                case Scalar::F32:
                {
                    float v;
                    std::memcpy(&v, p, 4);
                    return v;
                }
                case Scalar::F64:
                {
                    double v;
                    std::memcpy(&v, p, 8);
                    return v;
                }
            }
            return 0.0;
        }

        bool plyScalar(const std::string &name, Scalar &s)
        {
            static const std::pair<const char *, Scalar> names[] = {
                {"char", Scalar::I8},     {"int8", Scalar::I8},     {"uchar", Scalar::U8},   {"uint8", Scalar::U8},
                {"short", Scalar::I16},   {"int16", Scalar::I16},   {"ushort", Scalar::U16}, {"uint16", Scalar::U16},
                {"int", Scalar::I32},     {"int32", Scalar::I32},   {"uint", Scalar::U32},   {"uint32", Scalar::U32},
                {"float", Scalar::F32},   {"float32", Scalar::F32}, {"double", Scalar::F64}, {"float64", Scalar::F64}};
            for (const auto &n : names)
                if (name == n.first)
                {
                    s = n.second;
                    return true;
                }
            return false;
        }

        bool pcdScalar(char type, std::size_t size, Scalar &s)
        {
            if (type == 'F' && size == 4)
                s = Scalar::F32;
            else if (type == 'F' && size == 8)
                s = Scalar::F64;
            else if (type == 'I' && size == 1)
                s = Scalar::I8;
            else if (type == 'I' && size == 2)
                s = Scalar::I16;
            else if (type == 'I' && size == 4)
                s = Scalar::I32;
            else if (type == 'U' && size == 1)
                s = Scalar::U8;
            else if (type == 'U' && size == 2)
                s = Scalar::U16;
            else if (type == 'U' && size == 4)
                s = Scalar::U32;
            else
                return false;
            return true;
        }

        /// Indices of x y z and (optionally) the three normal fields among \a names; throws if x y z are missing.
        struct FieldSlots
        {
            int xyz[3] = {-1, -1, -1};
            int normal[3] = {-1, -1, -1};
        };

        FieldSlots findSlots(const std::vector<std::string> &names, const char *const normalNames[3],
                             const std::string &path)
        {
            FieldSlots s;
            const char *xyz[3] = {"x", "y", "z"};
            for (int i = 0; i < static_cast<int>(names.size()); ++i)
                for (int k = 0; k < 3; ++k)
                {
                    if (names[i] == xyz[k])
                        s.xyz[k] = i;
                    if (names[i] == normalNames[k])
                        s.normal[k] = i;
                }
            for (int k = 0; k < 3; ++k)
                if (s.xyz[k] < 0)
                    throwError(path, ": point fields lack '", xyz[k], "'");
            const int normals = (s.normal[0] >= 0) + (s.normal[1] >= 0) + (s.normal[2] >= 0);
            if (normals != 0 && normals != 3)
                throwError(path, ": point fields have some but not all of ", normalNames[0], " ", normalNames[1], " ",
                           normalNames[2]);
            return s;
        }

        /// Appends point \a i from its field values, checking finiteness and normalising the normal.
        void addPoint(PointCloud &cloud, const std::vector<double> &values, const FieldSlots &s, std::size_t i,
                      const std::string &path)
        {
            const Eigen::Vector3d p(values[s.xyz[0]], values[s.xyz[1]], values[s.xyz[2]]);
            if (!p.allFinite())
                throwError(path, ": point ", i, " is not finite (", p.x(), ", ", p.y(), ", ", p.z(), ")");
            cloud.points.push_back(p);
            if (s.normal[0] < 0)
                return;
            Eigen::Vector3d n(values[s.normal[0]], values[s.normal[1]], values[s.normal[2]]);
            const double len = n.norm();
            if (!std::isfinite(len) || !(len > 1e-12))
                throwError(path, ": normal of point ", i, " is zero or not finite");
            cloud.normals.push_back(n / len);
        }

        std::string readAll(const std::string &path)
        {
            std::error_code ec;
            if (std::filesystem::is_directory(path, ec))
                throwError(path, ": cannot read point cloud file: is a directory");
            std::ifstream file(path, std::ios::binary);
            if (!file)
                throwError(path, ": cannot open point cloud file");
            std::ostringstream text;
            text << file.rdbuf();
            if (file.bad())
                throwError(path, ": cannot read point cloud file");
            return text.str();
        }

        /// Next header line starting at \a pos (without its end of line); false at the end of the text.
        bool nextLine(const std::string &text, std::size_t &pos, std::string &line)
        {
            if (pos >= text.size())
                return false;
            std::size_t end = text.find('\n', pos);
            if (end == std::string::npos)
                end = text.size();
            line = text.substr(pos, end - pos);
            if (!line.empty() && line.back() == '\r')
                line.pop_back();
            pos = end + 1;
            return true;
        }

        PointCloud readPly(const std::string &text, const std::string &path)
        {
            struct Property
            {
                std::string name;
                Scalar type = Scalar::F32;
                bool list = false;
                Scalar countType = Scalar::U8;
            };
            struct Element
            {
                std::string name;
                std::size_t count = 0;
                std::vector<Property> properties;
            };
            std::size_t pos = 0;
            std::string line;
            if (!nextLine(text, pos, line) || line != "ply")
                throwError(path, ": not a PLY file (first line must be 'ply')");
            std::string format;
            std::vector<Element> elements;
            bool ended = false;
            while (nextLine(text, pos, line))
            {
                const std::vector<std::string> w = words(line);
                if (w.empty() || w[0] == "comment" || w[0] == "obj_info")
                    continue;
                if (w[0] == "end_header")
                {
                    ended = true;
                    break;
                }
                if (w[0] == "format" && w.size() == 3)
                    format = w[1];
                else if (w[0] == "element" && w.size() == 3)
                {
                    double count = 0.0;
                    if (!parseDouble(w[2], count) || count < 0 || count != std::floor(count) || count > 1e9)
                        throwError(path, ": PLY header: bad element count '", w[2], "'");
                    elements.push_back({w[1], static_cast<std::size_t>(count), {}});
                }
                else if (w[0] == "property" && !elements.empty())
                {
                    Property p;
                    bool ok = false;
                    if (w.size() == 5 && w[1] == "list")
                    {
                        p.list = true;
                        p.name = w[4];
                        ok = plyScalar(w[2], p.countType) && plyScalar(w[3], p.type);
                    }
                    else if (w.size() == 3)
                    {
                        p.name = w[2];
                        ok = plyScalar(w[1], p.type);
                    }
                    if (!ok)
                        throwError(path, ": PLY header: bad property line '", line, "'");
                    elements.back().properties.push_back(p);
                }
                else
                    throwError(path, ": PLY header: unexpected line '", line, "'");
            }
            if (!ended)
                throwError(path, ": PLY header has no end_header (truncated file?)");
            if (format != "ascii" && format != "binary_little_endian")
                throwError(path, ": PLY format '", format, "' not supported (ascii or binary_little_endian)");
            const bool ascii = format == "ascii";

            const char *const normalNames[3] = {"nx", "ny", "nz"};
            PointCloud cloud;
            bool sawVertex = false;
            std::istringstream is(ascii ? text.substr(pos) : std::string());
            is.imbue(std::locale::classic());
            for (const Element &e : elements)
            {
                const bool isVertex = e.name == "vertex";
                FieldSlots slots;
                if (isVertex)
                {
                    std::vector<std::string> names;
                    for (const Property &p : e.properties)
                    {
                        if (p.list)
                            throwError(path, ": PLY vertex property '", p.name, "' is a list (not supported)");
                        names.push_back(p.name);
                    }
                    slots = findSlots(names, normalNames, path);
                    sawVertex = true;
                    cloud.points.reserve(e.count);
                }
                std::vector<double> values(e.properties.size());
                for (std::size_t i = 0; i < e.count; ++i)
                {
                    for (std::size_t k = 0; k < e.properties.size(); ++k)
                    {
                        const Property &p = e.properties[k];
                        std::size_t n = 1;
                        if (p.list)
                        {
                            double c = 0.0;
                            if (ascii)
                                is >> c;
                            else
                            {
                                if (pos + scalarSize(p.countType) > text.size())
                                    throwError(path, ": PLY data truncated in element '", e.name, "' ", i);
                                c = readScalar(text.data() + pos, p.countType);
                                pos += scalarSize(p.countType);
                            }
                            if ((ascii && is.fail()) || c < 0 || c > 1e6)
                                throwError(path, ": PLY data: bad list count in element '", e.name, "' ", i);
                            n = static_cast<std::size_t>(c);
                        }
                        for (std::size_t j = 0; j < n; ++j)
                        {
                            double v = 0.0;
                            if (ascii)
                            {
                                std::string token;
                                if (!(is >> token))
                                    throwError(path, ": PLY data truncated in element '", e.name, "' ", i, " (file has ",
                                               "fewer values than its header announces)");
                                if (!parseDouble(token, v) && lower(token) != "nan" && lower(token) != "inf")
                                    throwError(path, ": PLY data: '", token, "' is not a number (element '", e.name,
                                               "' ", i, ")");
                                if (lower(token) == "nan")
                                    v = std::nan("");
                                else if (lower(token) == "inf")
                                    v = INFINITY;
                            }
                            else
                            {
                                if (pos + scalarSize(p.type) > text.size())
                                    throwError(path, ": PLY data truncated in element '", e.name, "' ", i,
                                               " (file shorter than its header announces)");
                                v = readScalar(text.data() + pos, p.type);
                                pos += scalarSize(p.type);
                            }
                            if (!p.list)
                                values[k] = v;
                        }
                    }
                    if (isVertex)
                        addPoint(cloud, values, slots, i, path);
                }
            }
            if (!sawVertex)
                throwError(path, ": PLY file has no 'vertex' element");
            if (cloud.points.empty())
                throwError(path, ": point cloud has no points");
            return cloud;
        }

        PointCloud readPcd(const std::string &text, const std::string &path)
        {
            std::size_t pos = 0;
            std::string line;
            std::vector<std::string> fields, types;
            std::vector<std::size_t> sizes, counts;
            double points = -1.0, width = -1.0, height = 1.0;
            std::string data;
            while (nextLine(text, pos, line))
            {
                const std::vector<std::string> w = words(line);
                if (w.empty() || w[0][0] == '#')
                    continue;
                const std::string key = w[0];
                const std::vector<std::string> rest(w.begin() + 1, w.end());
                auto numbers = [&](std::vector<std::size_t> &out) {
                    for (const std::string &s : rest)
                    {
                        double v = 0.0;
                        if (!parseDouble(s, v) || v < 0 || v != std::floor(v) || v > 1e9)
                            throwError(path, ": PCD header: bad ", key, " value '", s, "'");
                        out.push_back(static_cast<std::size_t>(v));
                    }
                };
                auto number = [&](double &out) {
                    if (rest.size() != 1 || !parseDouble(rest[0], out) || out < 0 || out != std::floor(out) || out > 1e9)
                        throwError(path, ": PCD header: bad ", key, " line '", line, "'");
                };
                if (key == "VERSION" || key == "VIEWPOINT")
                    continue;
                if (key == "FIELDS")
                    fields = rest;
                else if (key == "SIZE")
                    numbers(sizes);
                else if (key == "TYPE")
                    types = rest;
                else if (key == "COUNT")
                    numbers(counts);
                else if (key == "WIDTH")
                    number(width);
                else if (key == "HEIGHT")
                    number(height);
                else if (key == "POINTS")
                    number(points);
                else if (key == "DATA")
                {
                    if (rest.size() != 1)
                        throwError(path, ": PCD header: bad DATA line '", line, "'");
                    data = rest[0];
                    break;
                }
                else
                    throwError(path, ": PCD header: unexpected line '", line, "'");
            }
            if (data.empty())
                throwError(path, ": PCD header has no DATA line (truncated file?)");
            if (data != "ascii" && data != "binary")
                throwError(path, ": PCD DATA '", data, "' not supported (ascii or binary)");
            if (fields.empty())
                throwError(path, ": PCD header has no FIELDS");
            if (counts.empty())
                counts.assign(fields.size(), 1);
            if (sizes.size() != fields.size() || types.size() != fields.size() || counts.size() != fields.size())
                throwError(path, ": PCD header: FIELDS, SIZE, TYPE and COUNT must have the same number of entries");
            if (points < 0)
            {
                if (width < 0)
                    throwError(path, ": PCD header has neither POINTS nor WIDTH");
                points = width * height;
            }
            // one value slot per field (a field with COUNT > 1 keeps its first value; x y z normals have COUNT 1)
            std::vector<Scalar> scalars(fields.size());
            std::size_t stride = 0;
            for (std::size_t k = 0; k < fields.size(); ++k)
            {
                if (types[k].size() != 1 || !pcdScalar(types[k][0], sizes[k], scalars[k]))
                    throwError(path, ": PCD field '", fields[k], "': unsupported TYPE ", types[k], " SIZE ", sizes[k]);
                stride += sizes[k] * counts[k];
            }
            const char *const normalNames[3] = {"normal_x", "normal_y", "normal_z"};
            const FieldSlots slots = findSlots(fields, normalNames, path);
            const std::size_t n = static_cast<std::size_t>(points);
            PointCloud cloud;
            cloud.points.reserve(n);
            std::vector<double> values(fields.size());
            if (data == "binary")
            {
                if (pos + n * stride > text.size())
                    throwError(path, ": PCD binary data truncated: ", text.size() - std::min(pos, text.size()),
                               " bytes for ", n, " points of ", stride, " bytes");
                for (std::size_t i = 0; i < n; ++i)
                {
                    for (std::size_t k = 0; k < fields.size(); ++k)
                    {
                        values[k] = readScalar(text.data() + pos, scalars[k]);
                        pos += sizes[k] * counts[k];
                    }
                    addPoint(cloud, values, slots, i, path);
                }
            }
            else
            {
                std::size_t i = 0;
                while (i < n && nextLine(text, pos, line))
                {
                    const std::vector<std::string> w = words(line);
                    if (w.empty())
                        continue;
                    std::size_t expected = 0;
                    for (std::size_t c : counts)
                        expected += c;
                    if (w.size() != expected)
                        throwError(path, ": PCD point ", i, ": expected ", expected, " values, got ", w.size());
                    std::size_t t = 0;
                    for (std::size_t k = 0; k < fields.size(); ++k)
                    {
                        const std::string tok = lower(w[t]);
                        if (tok == "nan")
                            values[k] = std::nan("");
                        else if (!parseDouble(w[t], values[k]))
                            throwError(path, ": PCD point ", i, ": '", w[t], "' is not a number");
                        t += counts[k];
                    }
                    addPoint(cloud, values, slots, i, path);
                    ++i;
                }
                if (i < n)
                    throwError(path, ": PCD data truncated: ", i, " of ", n, " points");
            }
            if (cloud.points.empty())
                throwError(path, ": point cloud has no points");
            return cloud;
        }

        PointCloud readXyz(const std::string &text, const std::string &path)
        {
            PointCloud cloud;
            std::size_t pos = 0, lineNo = 0;
            std::string line;
            std::size_t columns = 0;
            const FieldSlots three = [] {
                FieldSlots s;
                s.xyz[0] = 0, s.xyz[1] = 1, s.xyz[2] = 2;
                return s;
            }();
            FieldSlots six = three;
            six.normal[0] = 3, six.normal[1] = 4, six.normal[2] = 5;
            std::vector<double> values(6);
            while (nextLine(text, pos, line))
            {
                ++lineNo;
                const std::size_t hash = line.find('#');
                if (hash != std::string::npos)
                    line.resize(hash);
                std::vector<std::string> w = words(line);
                if (w.empty())
                    continue;
                if (w.size() != 3 && w.size() != 6)
                    throwError(path, ": line ", lineNo, ": expected 3 or 6 numbers (x y z [nx ny nz]), got ", w.size());
                if (columns == 0)
                    columns = w.size();
                else if (w.size() != columns)
                    throwError(path, ": line ", lineNo, ": expected ", columns, " numbers like the lines before, got ",
                               w.size());
                for (std::size_t k = 0; k < w.size(); ++k)
                    if (!parseDouble(w[k], values[k]))
                        throwError(path, ": line ", lineNo, ": '", w[k], "' is not a number");
                addPoint(cloud, values, columns == 6 ? six : three, cloud.points.size(), path);
            }
            if (cloud.points.empty())
                throwError(path, ": point cloud has no points");
            return cloud;
        }
    }  // namespace

    PointCloud loadPointCloudFile(const std::string &path)
    {
        const std::string ext = lower(std::filesystem::path(path).extension().string());
        if (ext != ".ply" && ext != ".pcd" && ext != ".xyz")
            throwError(path, ": unknown point cloud file extension '", ext, "' (.ply, .pcd or .xyz)");
        const std::string text = readAll(path);
        if (ext == ".ply")
            return readPly(text, path);
        if (ext == ".pcd")
            return readPcd(text, path);
        return readXyz(text, path);
    }
    TriangleMesh convexHullMesh(const std::vector<Eigen::Vector3d> &points, const std::string &context)
    {
        if (points.size() < 4)
            throwError(context, ": ", points.size(), " points, a convex hull needs at least 4");
        std::vector<double> coords(3 * points.size());
        for (std::size_t i = 0; i < points.size(); ++i)
        {
            if (!points[i].allFinite())
                throwError(context, ": point ", i, " is not finite");
            for (int j = 0; j < 3; ++j)
                coords[3 * i + j] = points[i][j];
        }
        qhT qhStorage;
        qhT *qh = &qhStorage;
        char command[] = "qhull Qt";  // triangulated output
        static FILE *const quiet = std::fopen("/dev/null", "w");
        qh_zero(qh, quiet != nullptr ? quiet : stderr);
        const int exitCode = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, command,
                                          nullptr, quiet != nullptr ? quiet : stderr);
        TriangleMesh mesh;
        if (exitCode == 0)
        {
            std::vector<int> index(points.size(), -1);  // input point -> hull vertex
            facetT *facet;
            FORALLfacets
            {
                if (qh_setsize(qh, facet->vertices) != 3)
                    continue;
                Eigen::Vector3i tri;
                for (int k = 0; k < 3; ++k)
                {
                    const auto *vertex = static_cast<vertexT *>(facet->vertices->e[k].p);
                    const int id = qh_pointid(qh, vertex->point);
                    if (index[static_cast<std::size_t>(id)] < 0)
                    {
                        index[static_cast<std::size_t>(id)] = static_cast<int>(mesh.vertices.size());
                        mesh.vertices.push_back(points[static_cast<std::size_t>(id)]);
                    }
                    tri[k] = index[static_cast<std::size_t>(id)];
                }
                // wind it counter-clockwise about the facet's outward normal
                const Eigen::Vector3d n(facet->normal[0], facet->normal[1], facet->normal[2]);
                const Eigen::Vector3d &a = mesh.vertices[tri[0]], &b = mesh.vertices[tri[1]], &c = mesh.vertices[tri[2]];
                if ((b - a).cross(c - a).dot(n) < 0.0)
                    std::swap(tri[1], tri[2]);
                mesh.triangles.push_back(tri);
            }
        }
        qh_freeqhull(qh, !qh_ALL);
        int curLong = 0, totLong = 0;
        qh_memfreeshort(qh, &curLong, &totLong);
        if (exitCode != 0 || mesh.triangles.size() < 4)
            throwError(context, ": the points span no volume (coplanar, collinear or coincident): no convex hull");
        return mesh;
    }
}  // namespace ompl_grasp
