/* ompl_grasp_abstract: abstract a mesh or a point cloud into primitives (ObjectAbstractor, docs/ABSTRACTION.md).

   ompl_grasp_abstract --mesh FILE | --points FILE [--scale SX SY SZ] [--seed N] [--max-parts K]
                       [--json FILE] [--scene-snippet FILE]
   Prints the chosen representation, the fit errors of every category tried and the time; --json writes them
   (schema in docs/CLI.md), --scene-snippet a scene YAML collision object of the parts. Exit 0 on success, 2 on bad
   input (the message names the file and what is wrong). */

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/goals/ObjectAbstraction.h"
#include "ompl_grasp/validity/Mesh.h"

namespace
{
    using namespace ompl_grasp;
    using Json = nlohmann::ordered_json;

    Json vec(const Eigen::Vector3d &v)
    {
        return Json::array({v.x(), v.y(), v.z()});
    }

    Json quaternionXyzw(const Eigen::Isometry3d &X)
    {
        const Eigen::Quaterniond q(X.linear());
        return Json::array({q.x(), q.y(), q.z(), q.w()});
    }

    Json fitJson(const PrimitiveFitResult &f)
    {
        return Json{{"type", shapeTypeName(f.shape.type)},
                    {"dimensions", f.shape.dimensions},
                    {"position", vec(f.X_OP.translation())},
                    {"quaternion_xyzw", quaternionXyzw(f.X_OP)},
                    {"fit_rms", f.fitRms},
                    {"fit_p95", f.fitP95},
                    {"score", f.score},
                    {"within_tolerance", f.withinTolerance}};
    }

    Json partJson(const AbstractionPart &p)
    {
        Json j;
        if (p.convexPolyhedron)
        {
            j["type"] = "convex_polyhedron";
            Json vs = Json::array();
            for (const Eigen::Vector3d &v : p.vertices)
                vs.push_back(vec(v));
            j["vertices"] = vs;
        }
        else
        {
            j["type"] = shapeTypeName(p.shape.type);
            j["dimensions"] = p.shape.dimensions;
        }
        j["position"] = vec(p.X_OP.translation());
        j["quaternion_xyzw"] = quaternionXyzw(p.X_OP);
        j["fit_rms"] = p.fitRms;
        j["fit_p95"] = p.fitP95;
        j["size"] = p.size;
        j["points"] = p.pointCount;
        return j;
    }

    std::string describePart(const AbstractionPart &p)
    {
        std::ostringstream os;
        os << std::setprecision(4);
        if (p.convexPolyhedron)
            os << "convex_polyhedron (" << p.vertices.size() << " vertices)";
        else
        {
            os << shapeTypeName(p.shape.type) << " [";
            for (std::size_t i = 0; i < p.shape.dimensions.size(); ++i)
                os << (i ? ", " : "") << p.shape.dimensions[i];
            os << "]";
        }
        const Eigen::Vector3d t = p.X_OP.translation();
        os << " at (" << t.x() << ", " << t.y() << ", " << t.z() << "), rms " << 1e3 * p.fitRms << " mm, p95 "
           << 1e3 * p.fitP95 << " mm";
        return os.str();
    }

    /** A scene YAML collision object (scenes/README.md) holding the parts (a polyhedron as type convex_polyhedron,
        its vertices in the file's frame). */
    std::string sceneSnippet(const Abstraction &a, const std::string &source)
    {
        std::ostringstream os;
        os << std::setprecision(9);
        os << "# ompl_grasp_abstract of " << source << ": paste under world.collision_objects (poses in the file's "
              "frame: add the object's pose)\n"
              "- header: {frame_id: base_link}\n  id: Abstracted\n  primitives:\n";
        std::ostringstream poses;
        poses << std::setprecision(9);
        for (const AbstractionPart &p : a.parts)
        {
            if (p.convexPolyhedron)
            {
                os << "    - type: convex_polyhedron\n      vertices:\n";
                for (const Eigen::Vector3d &v : p.vertices)
                    os << "        - [" << v.x() << ", " << v.y() << ", " << v.z() << "]\n";
                poses << "    - position: [0, 0, 0]\n      orientation: [0, 0, 0, 1]\n";
                continue;
            }
            os << "    - type: " << shapeTypeName(p.shape.type) << "\n      dimensions: [";
            for (std::size_t i = 0; i < p.shape.dimensions.size(); ++i)
                os << (i ? ", " : "") << p.shape.dimensions[i];
            os << "]\n";
            const Eigen::Vector3d t = p.X_OP.translation();
            const Eigen::Quaterniond q(p.X_OP.linear());
            poses << "    - position: [" << t.x() << ", " << t.y() << ", " << t.z() << "]\n      orientation: ["
                  << q.x() << ", " << q.y() << ", " << q.z() << ", " << q.w() << "]\n";
        }
        os << "  primitive_poses:\n" << poses.str();
        return os.str();
    }

    void writeFile(const std::string &path, const std::string &text)
    {
        std::ofstream out(path);
        out << text;
        if (!out)
            throwError("cannot write '", path, "'");
    }
}  // namespace

int main(int argc, char **argv)
{
    CLI::App app{"ompl_grasp_abstract: abstract a mesh or a point cloud into primitives or a convex polyhedron"};
    std::string meshFile, pointsFile, jsonFile, snippetFile;
    std::vector<double> scale{1.0, 1.0, 1.0};
    unsigned seed = 1;
    int maxParts = AbstractionOptions().maxParts;
    auto *mesh = app.add_option("--mesh", meshFile, "triangle mesh (OBJ, STL, PLY, DAE, ...)");
    auto *points = app.add_option("--points", pointsFile, "point cloud (PLY, PCD, XYZ)");
    mesh->excludes(points);
    app.add_option("--scale", scale, "scale of the mesh along x y z (> 0)")->expected(3);
    app.add_option("--seed", seed, "seed of the surface sampling (>= 1)");
    app.add_option("--max-parts", maxParts, "largest number of parts of a non-convex object (>= 1)");
    app.add_option("--json", jsonFile, "write the result as JSON (schema: docs/CLI.md)");
    app.add_option("--scene-snippet", snippetFile, "write the parts as a scene YAML collision object");
    try
    {
        app.parse(argc, argv);
        if (meshFile.empty() && pointsFile.empty())
            throw CLI::ValidationError("--mesh or --points", "one of them is required");
    }
    catch (const CLI::ParseError &e)
    {
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }

    try
    {
        AbstractionOptions options;
        options.seed = seed;
        options.maxParts = maxParts;
        const ObjectAbstractor abstractor(options);
        const std::string source = meshFile.empty() ? pointsFile : meshFile;
        Abstraction a;
        std::size_t inputSize = 0;
        if (!meshFile.empty())
        {
            const TriangleMesh m = loadMeshFile(meshFile, Eigen::Vector3d(scale[0], scale[1], scale[2]));
            inputSize = m.triangles.size();
            a = abstractor.abstract(m);
        }
        else
        {
            const PointCloud c = loadPointCloudFile(pointsFile);
            inputSize = c.points.size();
            a = abstractor.abstract(c);
        }

        std::cout << std::setprecision(4) << source << ": " << inputSize << (meshFile.empty() ? " points" : " triangles")
                  << ", size " << a.size << " m, " << a.pointCount << " points fitted\n";
        std::cout << "representation: " << a.parts.size() << " part(s)\n";
        for (const AbstractionPart &p : a.parts)
            std::cout << "  " << describePart(p) << "\n";
        std::cout << "candidates (whole object; rms / p95 in mm, score):\n";
        for (const PrimitiveFitResult &f : a.candidates)
            std::cout << "  " << std::left << std::setw(15) << shapeTypeName(f.shape.type) << std::right
                      << std::setw(9) << 1e3 * f.fitRms << std::setw(9) << 1e3 * f.fitP95 << std::setw(10) << f.score
                      << (f.withinTolerance ? "  within tolerance" : "") << "\n";
        std::cout << "time: " << 1e3 * a.time << " ms\n";

        if (!jsonFile.empty())
        {
            Json j;
            j["schema"] = "ompl_grasp_abstract/1";
            j["source"] = source;
            j["input"] = meshFile.empty() ? "points" : "mesh";
            j["size"] = a.size;
            j["points"] = a.pointCount;
            Json parts = Json::array();
            for (const AbstractionPart &p : a.parts)
                parts.push_back(partJson(p));
            j["parts"] = parts;
            Json candidates = Json::array();
            for (const PrimitiveFitResult &f : a.candidates)
                candidates.push_back(fitJson(f));
            j["candidates"] = candidates;
            Json hull = Json::array();
            for (const Eigen::Vector3d &v : a.hullVertices)
                hull.push_back(vec(v));
            j["hull_vertices"] = hull;
            j["time"] = a.time;
            writeFile(jsonFile, j.dump(2) + "\n");
            std::cout << "wrote " << jsonFile << "\n";
        }
        if (!snippetFile.empty())
        {
            writeFile(snippetFile, sceneSnippet(a, source));
            std::cout << "wrote " << snippetFile << "\n";
        }
        return 0;
    }
    catch (const std::exception &e)
    {
        std::cerr << "ompl_grasp_abstract: " << e.what() << "\n";
        return 2;
    }
}
