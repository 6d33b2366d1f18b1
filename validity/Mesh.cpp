#include "ompl_grasp/validity/Mesh.h"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <unordered_map>

#include <Eigen/Geometry>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "ompl_grasp/Error.h"

namespace ompl_grasp
{
    namespace
    {
        /// Vertices closer than this (m) are joined into one.
        constexpr double kWeldTolerance = 1e-9;

        struct CellHash
        {
            std::size_t operator()(const Eigen::Matrix<std::int64_t, 3, 1> &c) const
            {
                std::uint64_t h = 1469598103934665603ull;
                for (int i = 0; i < 3; ++i)
                    h = (h ^ static_cast<std::uint64_t>(c[i])) * 1099511628211ull;
                return static_cast<std::size_t>(h);
            }
        };

        struct CellEqual
        {
            bool operator()(const Eigen::Matrix<std::int64_t, 3, 1> &a, const Eigen::Matrix<std::int64_t, 3, 1> &b) const
            {
                return a == b;
            }
        };

        /** Collects the triangles of an assimp node and its children in the file's frame (node transforms
            applied), appending to \a mesh; no checks here (cleanMesh does them). */
        void collectNode(const aiScene &scene, const aiNode &node, const aiMatrix4x4 &parent, TriangleMesh &mesh,
                         std::size_t &triangles, const std::string &path)
        {
            const aiMatrix4x4 X = parent * node.mTransformation;
            for (unsigned k = 0; k < node.mNumMeshes; ++k)
            {
                const aiMesh &m = *scene.mMeshes[node.mMeshes[k]];
                std::size_t faces = 0;
                for (unsigned f = 0; f < m.mNumFaces; ++f)
                    faces += m.mFaces[f].mNumIndices == 3 ? 1 : 0;
                triangles += faces;
                if (triangles > kMaxMeshTriangles)
                    throwError(path, ": mesh has more than ", kMaxMeshTriangles, " triangles (the limit)");
                const int base = static_cast<int>(mesh.vertices.size());
                for (unsigned v = 0; v < m.mNumVertices; ++v)
                {
                    const aiVector3D p = X * m.mVertices[v];
                    mesh.vertices.emplace_back(p.x, p.y, p.z);
                }
                for (unsigned f = 0; f < m.mNumFaces; ++f)
                {
                    const aiFace &face = m.mFaces[f];
                    if (face.mNumIndices != 3)
                        continue;  // points and lines carry no surface
                    mesh.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                                base + static_cast<int>(face.mIndices[1]),
                                                base + static_cast<int>(face.mIndices[2]));
                }
            }
            for (unsigned c = 0; c < node.mNumChildren; ++c)
                collectNode(scene, *node.mChildren[c], X, mesh, triangles, path);
        }
    }  // namespace

    TriangleMesh cleanMesh(TriangleMesh mesh, const std::string &context)
    {
        if (mesh.triangles.empty())
            throwError(context, ": empty mesh (no triangles)");
        if (mesh.triangles.size() > kMaxMeshTriangles)
            throwError(context, ": mesh has ", mesh.triangles.size(), " triangles, more than the limit ",
                       kMaxMeshTriangles);
        const int n = static_cast<int>(mesh.vertices.size());
        for (int i = 0; i < n; ++i)
            if (!mesh.vertices[i].allFinite())
                throwError(context, ": vertex ", i, " is not finite (", mesh.vertices[i].x(), ", ",
                           mesh.vertices[i].y(), ", ", mesh.vertices[i].z(), ")");
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
            for (int k = 0; k < 3; ++k)
            {
                const int i = mesh.triangles[t][k];
                if (i < 0 || i >= n)
                    throwError(context, ": triangle ", t, " vertex index ", i, " out of range [0, ", n, ")");
            }

        // Weld: hash grid of cell size kWeldTolerance; a vertex joins an earlier one within the tolerance in its
        // cell or the 26 around it, so the result does not depend on where cell borders fall.
        std::unordered_map<Eigen::Matrix<std::int64_t, 3, 1>, int, CellHash, CellEqual> grid;
        grid.reserve(mesh.vertices.size());
        std::vector<Eigen::Vector3d> welded;
        welded.reserve(mesh.vertices.size());
        std::vector<int> remap(mesh.vertices.size());
        for (int i = 0; i < n; ++i)
        {
            const Eigen::Vector3d &p = mesh.vertices[i];
            if (p.cwiseAbs().maxCoeff() > 1e6)
                throwError(context, ": vertex ", i, " is more than 1e6 m from the origin");
            const Eigen::Matrix<std::int64_t, 3, 1> cell = (p / kWeldTolerance).array().floor().cast<std::int64_t>();
            int found = -1;
            for (int dx = -1; dx <= 1 && found < 0; ++dx)
                for (int dy = -1; dy <= 1 && found < 0; ++dy)
                    for (int dz = -1; dz <= 1 && found < 0; ++dz)
                    {
                        const auto it = grid.find(cell + Eigen::Matrix<std::int64_t, 3, 1>(dx, dy, dz));
                        if (it != grid.end() && (welded[it->second] - p).norm() <= kWeldTolerance)
                            found = it->second;
                    }
            if (found < 0)
            {
                found = static_cast<int>(welded.size());
                welded.push_back(p);
                grid.emplace(cell, found);
            }
            remap[i] = found;
        }
        std::vector<Eigen::Vector3i> triangles;
        triangles.reserve(mesh.triangles.size());
        for (const Eigen::Vector3i &t : mesh.triangles)
        {
            const Eigen::Vector3i w(remap[t[0]], remap[t[1]], remap[t[2]]);
            if (w[0] != w[1] && w[1] != w[2] && w[0] != w[2])
                triangles.push_back(w);
        }
        if (triangles.empty())
            throwError(context, ": every triangle is degenerate (repeats a vertex after joining identical vertices)");
        // keep only vertices some triangle uses
        std::vector<int> used(welded.size(), -1);
        TriangleMesh out;
        out.triangles.reserve(triangles.size());
        for (Eigen::Vector3i t : triangles)
        {
            for (int k = 0; k < 3; ++k)
            {
                if (used[t[k]] < 0)
                {
                    used[t[k]] = static_cast<int>(out.vertices.size());
                    out.vertices.push_back(welded[t[k]]);
                }
                t[k] = used[t[k]];
            }
            out.triangles.push_back(t);
        }
        return out;
    }

    TriangleMesh loadMeshFile(const std::string &path, const Eigen::Vector3d &scale)
    {
        if (!scale.allFinite() || !(scale.minCoeff() > 0.0))
            throwError(path, ": mesh scale must be finite and > 0 in every component, got [", scale.x(), ", ",
                       scale.y(), ", ", scale.z(), "]");
        std::error_code ec;
        if (std::filesystem::is_directory(path, ec))
            throwError(path, ": cannot read mesh file: is a directory");
        {
            std::ifstream probe(path, std::ios::binary);
            if (!probe)
                throwError(path, ": cannot open mesh file");
        }
        const std::string ext = std::filesystem::path(path).extension().string();
        Assimp::Importer importer;
        if (ext.empty() || !importer.IsExtensionSupported(ext))
            throwError(path, ": unknown mesh file extension '", ext, "' (OBJ, STL, PLY, DAE and the other formats "
                       "assimp reads)");
        // the file's own frame: no Collada up-axis rotation (ROS meshes are z-up already)
        importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
        // drop points and lines (no surface) so they do not reach the triangle list
        importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
        const aiScene *scene = importer.ReadFile(
            path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
        if (scene == nullptr || scene->mRootNode == nullptr)
            throwError(path, ": cannot read mesh file: ", importer.GetErrorString());
        if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)
            throwError(path, ": cannot read mesh file: incomplete (truncated or damaged) file");
        TriangleMesh mesh;
        std::size_t triangles = 0;
        collectNode(*scene, *scene->mRootNode, aiMatrix4x4(), mesh, triangles, path);
        for (Eigen::Vector3d &v : mesh.vertices)
            v = v.cwiseProduct(scale);
        return cleanMesh(std::move(mesh), path);
    }

    double meshSignedVolume(const TriangleMesh &mesh)
    {
        double v = 0.0;
        for (const Eigen::Vector3i &t : mesh.triangles)
            v += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]])) / 6.0;
        return v;
    }
}  // namespace ompl_grasp
