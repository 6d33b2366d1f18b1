/* ompl_grasp: triangle meshes and point clouds of real objects, as loaded from files or scene YAML. */
#ifndef OMPL_GRASP_VALIDITY_MESH_H
#define OMPL_GRASP_VALIDITY_MESH_H

#include <string>
#include <vector>

#include <Eigen/Core>

namespace ompl_grasp
{
    /** \brief A triangle mesh in its own frame (m). Vertices are welded (no two closer than 1e-9 m) and finite;
        every triangle indexes three distinct vertices. Winding may be inconsistent (real files); code that needs
        outward normals orients them itself. */
    struct TriangleMesh
    {
        std::vector<Eigen::Vector3d> vertices;
        std::vector<Eigen::Vector3i> triangles;
    };

    /** \brief A point cloud in its own frame (m); \a normals is empty or has one unit vector per point. */
    struct PointCloud
    {
        std::vector<Eigen::Vector3d> points;
        std::vector<Eigen::Vector3d> normals;
    };

    /** \brief Signed volume (m^3) enclosed by \a mesh (divergence theorem): the volume of a closed, outward-wound
        surface; negative when wound inward; meaningless for an open surface. */
    double meshSignedVolume(const TriangleMesh &mesh);

    /** \brief Largest number of triangles loadMeshFile() and the scene loader accept (documented limit). */
    constexpr std::size_t kMaxMeshTriangles = 2000000;

    /** \brief Load a mesh file (OBJ, STL, PLY, DAE, ... via assimp): all meshes of the file in the file's frame,
        triangulated, identical vertices joined, each vertex multiplied component-wise by \a scale. Throws
        ompl_grasp::Error naming \a path for an unreadable or truncated file, an unknown extension, no triangles,
        NaN/inf vertices, more than kMaxMeshTriangles triangles, or a scale component <= 0. */
    TriangleMesh loadMeshFile(const std::string &path, const Eigen::Vector3d &scale = Eigen::Vector3d::Ones());

    /** \brief Checks a mesh given inline (e.g. MoveIt's shape_msgs/Mesh), welds duplicate vertices and drops
        degenerate triangles; throws ompl_grasp::Error prefixed by \a context for no triangles, indices out of
        range, NaN/inf vertices or too many triangles. */
    TriangleMesh cleanMesh(TriangleMesh mesh, const std::string &context);

    /** \brief Load a point cloud: PLY (ASCII or binary, x y z and optional nx ny nz), PCD (ASCII or binary,
        fields x y z [normal_x normal_y normal_z]) or XYZ (text, 3 or 6 numbers per line). Throws
        ompl_grasp::Error naming \a path for an unreadable or truncated file, an unknown extension, NaN/inf
        values or no points. */
    PointCloud loadPointCloudFile(const std::string &path);

    /** \brief The convex hull of \a points as a closed, outward-wound triangle mesh (qhull, triangulated facets):
        the collision geometry of a point-cloud object. Throws ompl_grasp::Error prefixed by \a context for fewer
        than 4 points, non-finite points, or points that span no volume (coplanar, collinear, coincident). */
    TriangleMesh convexHullMesh(const std::vector<Eigen::Vector3d> &points, const std::string &context);
}  // namespace ompl_grasp

#endif
