/* Tests for the mesh and point cloud loaders (validity/Mesh.h), meshes and planes in scenes (validity/Scene.h) and
   their collision geometry (validity/CollisionScene.h). */
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/validity/CollisionScene.h"
#include "ompl_grasp/validity/Mesh.h"
#include "ompl_grasp/validity/Scene.h"
#include "../test_common.h"

using namespace ompl_grasp;

namespace
{
    /// A fresh directory for this test's files.
    std::string tempDir()
    {
        const ::testing::TestInfo *info = ::testing::UnitTest::GetInstance()->current_test_info();
        const std::string dir = std::string(::testing::TempDir()) + "ompl_grasp_mesh_" + info->test_suite_name() +
                                "_" + info->name();
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
        return dir;
    }

    std::string write(const std::string &dir, const std::string &name, const std::string &bytes)
    {
        const std::string path = dir + "/" + name;
        std::ofstream(path, std::ios::binary) << bytes;
        return path;
    }

    /// Corner k (bits x, y, z) of the box of half sizes e.
    Eigen::Vector3d corner(int k, const Eigen::Vector3d &e)
    {
        return Eigen::Vector3d((k & 1) ? e.x() : -e.x(), (k & 2) ? e.y() : -e.y(), (k & 4) ? e.z() : -e.z());
    }

    /// The 12 triangles of a box (corner indices, outward winding).
    const int kBoxFaces[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                                  {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};

    TriangleMesh boxMesh(const Eigen::Vector3d &size)
    {
        TriangleMesh m;
        for (int k = 0; k < 8; ++k)
            m.vertices.push_back(corner(k, size / 2.0));
        for (const auto &f : kBoxFaces)
            m.triangles.emplace_back(f[0], f[1], f[2]);
        return m;
    }

    /** A box as a triangle soup OBJ: every triangle with its own three vertices, every other triangle wound the
        wrong way, and a second, overlapping copy shifted by \a offset (two pieces, as convex decompositions ship). */
    std::string soupObj(const Eigen::Vector3d &size, const Eigen::Vector3d &offset)
    {
        std::ostringstream os;
        os.precision(17);
        int n = 0;
        for (int piece = 0; piece < 2; ++piece)
            for (int t = 0; t < 12; ++t)
            {
                for (int k = 0; k < 3; ++k)
                {
                    const Eigen::Vector3d v = corner(kBoxFaces[t][k], size / 2.0) + (piece ? offset : Eigen::Vector3d::Zero());
                    os << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
                }
                n += 3;
                if (t % 2)
                    os << "f " << n - 2 << " " << n - 1 << " " << n << "\n";
                else
                    os << "f " << n << " " << n - 1 << " " << n - 2 << "\n";
            }
        return os.str();
    }

    std::string asciiStl(const TriangleMesh &m)
    {
        std::ostringstream os;
        os.precision(17);
        os << "solid box\n";
        for (const auto &t : m.triangles)
        {
            os << " facet normal 0 0 0\n  outer loop\n";
            for (int k = 0; k < 3; ++k)
                os << "   vertex " << m.vertices[t[k]].x() << " " << m.vertices[t[k]].y() << " " << m.vertices[t[k]].z()
                   << "\n";
            os << "  endloop\n endfacet\n";
        }
        os << "endsolid box\n";
        return os.str();
    }

    std::string binaryStl(const TriangleMesh &m, std::uint32_t announced)
    {
        std::string out(80, ' ');
        out.append(reinterpret_cast<const char *>(&announced), 4);
        for (const auto &t : m.triangles)
        {
            float f[12] = {0, 0, 0};
            for (int k = 0; k < 3; ++k)
                for (int a = 0; a < 3; ++a)
                    f[3 + 3 * k + a] = static_cast<float>(m.vertices[t[k]][a]);
            out.append(reinterpret_cast<const char *>(f), sizeof(f));
            out.append(2, '\0');
        }
        return out;
    }

    Eigen::Vector3d lowerCorner(const TriangleMesh &m)
    {
        Eigen::Vector3d lo = m.vertices.front();
        for (const auto &v : m.vertices)
            lo = lo.cwiseMin(v);
        return lo;
    }
    Eigen::Vector3d upperCorner(const TriangleMesh &m)
    {
        Eigen::Vector3d hi = m.vertices.front();
        for (const auto &v : m.vertices)
            hi = hi.cwiseMax(v);
        return hi;
    }
}  // namespace

// ---- mesh files ----

TEST(MeshLoader, ObjTriangleSoupWithMixedWindingAndTwoPiecesLoads)
{
    const std::string dir = tempDir();
    const std::string path = write(dir, "soup.obj", soupObj({0.2, 0.1, 0.3}, {0.05, 0, 0}));
    const TriangleMesh m = loadMeshFile(path);
    EXPECT_EQ(m.vertices.size(), 16u);  // two boxes, welded
    EXPECT_EQ(m.triangles.size(), 24u);
    EXPECT_TRUE(lowerCorner(m).isApprox(Eigen::Vector3d(-0.1, -0.05, -0.15), 1e-6));
    EXPECT_TRUE(upperCorner(m).isApprox(Eigen::Vector3d(0.15, 0.05, 0.15), 1e-6));
    for (const auto &t : m.triangles)
        EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);

    const TriangleMesh scaled = loadMeshFile(path, Eigen::Vector3d(2, 1, 0.5));
    EXPECT_TRUE(upperCorner(scaled).isApprox(Eigen::Vector3d(0.3, 0.05, 0.075), 1e-6));
}

TEST(MeshLoader, AsciiStlBinaryStlAndAsciiPlyLoad)
{
    const std::string dir = tempDir();
    const TriangleMesh box = boxMesh({0.4, 0.2, 0.1});
    for (const std::string &path :
         {write(dir, "box_ascii.stl", asciiStl(box)), write(dir, "box_binary.stl", binaryStl(box, 12))})
    {
        SCOPED_TRACE(path);
        const TriangleMesh m = loadMeshFile(path);
        EXPECT_EQ(m.vertices.size(), 8u);
        EXPECT_EQ(m.triangles.size(), 12u);
        EXPECT_TRUE(upperCorner(m).isApprox(Eigen::Vector3d(0.2, 0.1, 0.05), 1e-6));
    }
    std::ostringstream ply;
    ply << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
           "element face 12\nproperty list uchar int vertex_indices\nend_header\n";
    for (const auto &v : box.vertices)
        ply << v.x() << " " << v.y() << " " << v.z() << "\n";
    for (const auto &t : box.triangles)
        ply << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
    const TriangleMesh m = loadMeshFile(write(dir, "box.ply", ply.str()));
    EXPECT_EQ(m.triangles.size(), 12u);
    EXPECT_TRUE(lowerCorner(m).isApprox(Eigen::Vector3d(-0.2, -0.1, -0.05), 1e-6));
}

TEST(MeshLoader, ColladaKeepsTheFilesFrame)
{
    // one triangle, Z_UP: assimp's conversion to y-up is off, so z stays z (ROS meshes are z-up)
    const std::string dae = R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tri" name="tri"><mesh>
      <source id="tri-pos"><float_array id="tri-pos-array" count="9">0 0 0 0.1 0 0 0 0 0.3</float_array>
        <technique_common><accessor source="#tri-pos-array" count="3" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
        </accessor></technique_common></source>
      <vertices id="tri-vtx"><input semantic="POSITION" source="#tri-pos"/></vertices>
      <triangles count="1"><input semantic="VERTEX" source="#tri-vtx" offset="0"/><p>0 1 2</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#tri"/></node></visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
    const TriangleMesh m = loadMeshFile(write(tempDir(), "tri.dae", dae));
    ASSERT_EQ(m.triangles.size(), 1u);
    EXPECT_TRUE(upperCorner(m).isApprox(Eigen::Vector3d(0.1, 0, 0.3), 1e-6)) << upperCorner(m).transpose();
}

TEST(MeshLoader, BadFilesNameTheFileAndTheProblem)
{
    const std::string dir = tempDir();
    const TriangleMesh box = boxMesh({0.4, 0.2, 0.1});
    const std::string good = write(dir, "good.stl", asciiStl(box));
    EXPECT_ERROR_MATCHES(loadMeshFile(dir + "/missing.obj"), "missing\\.obj: cannot open mesh file");
    EXPECT_ERROR_MATCHES(loadMeshFile(dir), "is a directory");
    EXPECT_ERROR_MATCHES(loadMeshFile(write(dir, "box.foo", "hello")), "box\\.foo: unknown mesh file extension '\\.foo'");
    EXPECT_ERROR_MATCHES(loadMeshFile(write(dir, "noext", "hello")), "noext: unknown mesh file extension");
    // binary STL announcing 12 triangles but holding 2
    TriangleMesh two = box;
    two.triangles.resize(2);
    EXPECT_ERROR_MATCHES(loadMeshFile(write(dir, "truncated.stl", binaryStl(two, 12))), "truncated\\.stl: ");
    EXPECT_ERROR_MATCHES(loadMeshFile(write(dir, "short.stl", std::string(40, 'x'))), "short\\.stl: ");
    // vertices only, no faces: empty
    EXPECT_ERROR_MATCHES(loadMeshFile(write(dir, "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n")), "points\\.obj: ");
    EXPECT_ERROR_MATCHES(loadMeshFile(write(dir, "empty.obj", "")), "empty\\.obj: ");
    // a face indexing a vertex that is not there
    EXPECT_ERROR_MATCHES(loadMeshFile(write(dir, "range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")), "range\\.obj: ");
    // every triangle degenerate
    EXPECT_ERROR_MATCHES(loadMeshFile(write(dir, "degenerate.obj", "v 0 0 0\nv 0 0 0\nv 0 1 0\nf 1 2 3\n")),
                         "degenerate\\.obj: ");
    for (const Eigen::Vector3d &scale : {Eigen::Vector3d(1, 0, 1), Eigen::Vector3d(-1, 1, 1),
                                         Eigen::Vector3d(1, 1, std::nan(""))})
        EXPECT_ERROR_MATCHES(loadMeshFile(good, scale), "good\\.stl: mesh scale must be finite and > 0");
}

TEST(MeshLoader, CleanMeshChecksAndWelds)
{
    TriangleMesh soup;
    for (const auto &f : kBoxFaces)
        for (int k = 0; k < 3; ++k)
        {
            soup.vertices.push_back(corner(f[k], {0.1, 0.1, 0.1}) + Eigen::Vector3d::Constant(1e-11 * k));
            soup.triangles.emplace_back();
        }
    soup.triangles.clear();
    for (int t = 0; t < 12; ++t)
        soup.triangles.emplace_back(3 * t, 3 * t + 1, 3 * t + 2);
    soup.triangles.emplace_back(0, 0, 1);  // degenerate: dropped
    const TriangleMesh m = cleanMesh(soup, "ctx");
    EXPECT_EQ(m.vertices.size(), 8u);
    EXPECT_EQ(m.triangles.size(), 12u);

    EXPECT_ERROR_MATCHES(cleanMesh(TriangleMesh{}, "inline mesh"), "^inline mesh: empty mesh");
    TriangleMesh bad = boxMesh({1, 1, 1});
    bad.vertices[3].y() = std::nan("");
    EXPECT_ERROR_MATCHES(cleanMesh(bad, "ctx"), "^ctx: vertex 3 is not finite");
    bad = boxMesh({1, 1, 1});
    bad.vertices[2].z() = INFINITY;
    EXPECT_ERROR_MATCHES(cleanMesh(bad, "ctx"), "^ctx: vertex 2 is not finite");
    bad = boxMesh({1, 1, 1});
    bad.triangles[5][1] = 8;
    EXPECT_ERROR_MATCHES(cleanMesh(bad, "ctx"), "^ctx: triangle 5 vertex index 8 out of range \\[0, 8\\)");
    bad.triangles[5][1] = -1;
    EXPECT_ERROR_MATCHES(cleanMesh(bad, "ctx"), "^ctx: triangle 5 vertex index -1 out of range");
    TriangleMesh huge = boxMesh({1, 1, 1});
    huge.triangles.assign(kMaxMeshTriangles + 1, Eigen::Vector3i(0, 1, 2));
    EXPECT_ERROR_MATCHES(cleanMesh(std::move(huge), "ctx"), "^ctx: mesh has 2000001 triangles, more than the limit");
}

// ---- point cloud files ----

TEST(PointCloudLoader, ReadsPlyPcdAndXyz)
{
    const std::string dir = tempDir();
    const std::vector<Eigen::Vector3d> pts = {{0.1, 0.2, 0.3}, {-1, 0.5, 2}, {0, 0, 1e-3}};
    const std::vector<Eigen::Vector3d> nrm = {{0, 0, 2}, {1, 0, 0}, {0, 1, 0}};  // the first is normalised
    auto check = [&](const PointCloud &c, bool normals) {
        ASSERT_EQ(c.points.size(), 3u);
        for (std::size_t i = 0; i < 3; ++i)
            EXPECT_LT((c.points[i] - pts[i]).norm(), 1e-6) << i;
        if (!normals)
        {
            EXPECT_TRUE(c.normals.empty());
            return;
        }
        ASSERT_EQ(c.normals.size(), 3u);
        for (std::size_t i = 0; i < 3; ++i)
            EXPECT_LT((c.normals[i] - nrm[i].normalized()).norm(), 1e-6) << i;
    };

    {
        std::ostringstream os;
        os << "ply\nformat ascii 1.0\ncomment made by a test\nelement vertex 3\nproperty float x\nproperty float y\n"
              "property float z\nproperty float nx\nproperty float ny\nproperty float nz\nelement face 1\n"
              "property list uchar int vertex_indices\nend_header\n";
        for (int i = 0; i < 3; ++i)
            os << pts[i].transpose() << " " << nrm[i].transpose() << "\n";
        os << "3 0 1 2\n";
        check(loadPointCloudFile(write(dir, "a.ply", os.str())), true);
    }
    std::string binaryPly;
    {
        // an element before the vertices (skipped), double x y z, a uchar colour in between
        std::string os = "ply\r\nformat binary_little_endian 1.0\r\nelement camera 1\r\nproperty list uchar float k\r\n"
                         "element vertex 3\r\nproperty double x\r\nproperty double y\r\nproperty uchar red\r\n"
                         "property double z\r\nend_header\r\n";
        const unsigned char two = 2;
        const float k[2] = {1.f, 2.f};
        os.append(reinterpret_cast<const char *>(&two), 1);
        os.append(reinterpret_cast<const char *>(k), 8);
        for (const auto &p : pts)
        {
            os.append(reinterpret_cast<const char *>(&p.x()), 8);
            os.append(reinterpret_cast<const char *>(&p.y()), 8);
            os.append(1, 'r');
            os.append(reinterpret_cast<const char *>(&p.z()), 8);
        }
        binaryPly = os;
        check(loadPointCloudFile(write(dir, "b.ply", os)), false);
    }
    {
        std::ostringstream os;
        os << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z normal_x normal_y normal_z curvature\nSIZE 4 4 4 4 4 4 4\n"
              "TYPE F F F F F F F\nCOUNT 1 1 1 1 1 1 1\nWIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\n"
              "DATA ascii\n";
        for (int i = 0; i < 3; ++i)
            os << pts[i].transpose() << " " << nrm[i].transpose() << " 0\n";
        check(loadPointCloudFile(write(dir, "a.pcd", os.str())), true);
    }
    {
        std::string os = "VERSION .7\nFIELDS rgb x y z\nSIZE 4 4 4 8\nTYPE U F F F\nCOUNT 1 1 1 1\nWIDTH 3\nHEIGHT 1\n"
                         "POINTS 3\nDATA binary\n";
        for (const auto &p : pts)
        {
            const std::uint32_t rgb = 0xff00ff;
            const float x = static_cast<float>(p.x()), y = static_cast<float>(p.y());
            os.append(reinterpret_cast<const char *>(&rgb), 4);
            os.append(reinterpret_cast<const char *>(&x), 4);
            os.append(reinterpret_cast<const char *>(&y), 4);
            os.append(reinterpret_cast<const char *>(&p.z()), 8);
        }
        check(loadPointCloudFile(write(dir, "b.pcd", os)), false);
        // truncated binary PCD
        EXPECT_ERROR_MATCHES(loadPointCloudFile(write(dir, "t.pcd", os.substr(0, os.size() - 5))),
                             "t\\.pcd: PCD binary data truncated");
    }
    {
        std::ostringstream os;
        os << "# x y z nx ny nz\n";
        for (int i = 0; i < 3; ++i)
            os << pts[i].transpose() << " " << nrm[i].transpose() << "\n\n";
        check(loadPointCloudFile(write(dir, "a.xyz", os.str())), true);
        std::ostringstream plain;
        for (int i = 0; i < 3; ++i)
            plain << pts[i].transpose() << "\n";
        check(loadPointCloudFile(write(dir, "b.xyz", plain.str())), false);
    }

    // bad input
    EXPECT_ERROR_MATCHES(loadPointCloudFile(write(dir, "t.ply", binaryPly.substr(0, binaryPly.size() - 3))),
                         "t\\.ply: PLY data truncated in element 'vertex' 2");
    EXPECT_ERROR_MATCHES(loadPointCloudFile(write(dir, "h.ply", "ply\nformat ascii 1.0\nelement vertex 3\n")),
                         "h\\.ply: PLY header has no end_header");
    EXPECT_ERROR_MATCHES(loadPointCloudFile(write(dir, "n.ply", "ply\nformat ascii 1.0\nelement vertex 0\n"
                                                                "property float x\nproperty float y\nproperty float z\n"
                                                                "end_header\n")),
                         "n\\.ply: point cloud has no points");
    EXPECT_ERROR_MATCHES(loadPointCloudFile(write(dir, "s.ply", "ply\nformat ascii 1.0\nelement vertex 2\n"
                                                                "property float x\nproperty float y\nproperty float z\n"
                                                                "end_header\n1 2 3\n4 5\n")),
                         "s\\.ply: PLY data truncated");
    EXPECT_ERROR_MATCHES(loadPointCloudFile(write(dir, "nan.ply", "ply\nformat ascii 1.0\nelement vertex 1\n"
                                                                  "property float x\nproperty float y\nproperty float z\n"
                                                                  "end_header\n1 nan 3\n")),
                         "nan\\.ply: point 0 is not finite");
    EXPECT_ERROR_MATCHES(loadPointCloudFile(write(dir, "big.ply", "ply\nformat binary_big_endian 1.0\nend_header\n")),
                         "big\\.ply: PLY format 'binary_big_endian' not supported");
    EXPECT_ERROR_MATCHES(loadPointCloudFile(write(dir, "e.xyz", "# nothing\n\n")), "e\\.xyz: point cloud has no points");
    EXPECT_ERROR_MATCHES(loadPointCloudFile(write(dir, "w.xyz", "1 2 3\n1 2\n")), "w\\.xyz: line 2: expected 3 or 6");
    EXPECT_ERROR_MATCHES(loadPointCloudFile(write(dir, "x.xyz", "1 2 abc\n")), "x\\.xyz: line 1: 'abc' is not a number");
    EXPECT_ERROR_MATCHES(loadPointCloudFile(write(dir, "z.xyz", "1 2 3 0 0 0\n")), "z\\.xyz: normal of point 0 is zero");
    EXPECT_ERROR_MATCHES(loadPointCloudFile(write(dir, "c.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 0\n"
                                                                "DATA ascii\n")),
                         "c\\.pcd: point cloud has no points");
    EXPECT_ERROR_MATCHES(loadPointCloudFile(write(dir, "d.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 2\n"
                                                                "DATA ascii\n1 2 3\n")),
                         "d\\.pcd: PCD data truncated: 1 of 2 points");
    EXPECT_ERROR_MATCHES(loadPointCloudFile(write(dir, "f.pcd", "FIELDS x y\nSIZE 4 4\nTYPE F F\nPOINTS 1\n"
                                                                "DATA ascii\n1 2\n")),
                         "f\\.pcd: point fields lack 'z'");
    EXPECT_ERROR_MATCHES(loadPointCloudFile(write(dir, "cloud.txt", "1 2 3\n")),
                         "cloud\\.txt: unknown point cloud file extension '\\.txt'");
    EXPECT_ERROR_MATCHES(loadPointCloudFile(dir + "/absent.ply"), "absent\\.ply: cannot open point cloud file");
}

// ---- scenes ----

namespace
{
    const char *kMeshScene = R"(world:
  collision_objects:
    - id: Inline
      pose: {position: [1, 0, 0], orientation: [0, 0, 0.7071067811865476, 0.7071067811865476]}
      meshes:
        - vertices: [{x: 0, y: 0, z: 0}, {x: 0.1, y: 0, z: 0}, {x: 0, y: 0.2, z: 0}, {x: 0, y: 0, z: 0.3}]
          triangles: [{vertex_indices: [0, 1, 2]}, {vertex_indices: [0, 1, 3]}, {vertex_indices: [0, 2, 3]},
                      {vertex_indices: [1, 2, 3]}]
      mesh_poses:
        - position: [0, 0, 0.5]
          orientation: [0, 0, 0, 1]
    - id: FromFile
      meshes:
        - mesh_file: objects/soup.obj
          scale: [2, 1, 1]
      mesh_poses:
        - {position: [0, 1, 0], orientation: [0, 0, 0, 1]}
      primitives: [{type: sphere, dimensions: [0.05]}]
      primitive_poses: [{position: [0, 1, 1], orientation: [0, 0, 0, 1]}]
    - id: Floor
      planes: [{coef: [0, 0, 2, -1]}]
      plane_poses: [{position: [0, 0, 0.1], orientation: [0, 0, 0, 1]}]
)";
}

TEST(SceneMeshes, InlineMoveItMeshMeshFileAndPlaneLoad)
{
    const std::string dir = tempDir();
    std::filesystem::create_directories(dir + "/objects");
    write(dir, "objects/soup.obj", soupObj({0.2, 0.1, 0.3}, {0.05, 0, 0}));
    const std::string path = write(dir, "scene.yaml", kMeshScene);
    const Scene scene = loadScene(path);
    ASSERT_EQ(scene.objects.size(), 3u);

    const SceneObject &inl = scene.objects[0];
    EXPECT_TRUE(inl.primitives.empty());
    ASSERT_EQ(inl.meshes.size(), 1u);
    EXPECT_EQ(inl.meshes[0].mesh->vertices.size(), 4u);
    EXPECT_EQ(inl.meshes[0].mesh->triangles.size(), 4u);
    EXPECT_TRUE(inl.meshes[0].sourceFile.empty());
    // mesh_poses are relative to the object pose (rotated 90 degrees about z, moved by x 1)
    EXPECT_LT((inl.meshes[0].X_WM * Eigen::Vector3d(0.1, 0, 0) - Eigen::Vector3d(1, 0.1, 0.5)).norm(), 1e-9);
    EXPECT_TRUE(inl.hasMeshesOrPlanes());

    const SceneObject &file = scene.objects[1];
    ASSERT_EQ(file.meshes.size(), 1u);
    ASSERT_EQ(file.primitives.size(), 1u);
    EXPECT_EQ(file.meshes[0].mesh->triangles.size(), 24u);
    EXPECT_TRUE(upperCorner(*file.meshes[0].mesh).isApprox(Eigen::Vector3d(0.3, 0.05, 0.15), 1e-6));
    EXPECT_EQ(file.meshes[0].scale, Eigen::Vector3d(2, 1, 1));
    EXPECT_NE(file.meshes[0].sourceFile.find("objects/soup.obj"), std::string::npos);

    const SceneObject &floor = scene.objects[2];
    ASSERT_EQ(floor.planes.size(), 1u);
    EXPECT_LT((floor.planes[0].coef - Eigen::Vector4d(0, 0, 1, -0.5)).norm(), 1e-12);  // normalised

    // the YAML writer round-trips meshes (inline, world poses) and planes
    const Scene again = parseScene(sceneToYaml(scene), "again.yaml");
    ASSERT_EQ(again.objects.size(), 3u);
    EXPECT_EQ(again.objects[1].meshes[0].mesh->vertices, file.meshes[0].mesh->vertices);
    EXPECT_EQ(again.objects[1].meshes[0].mesh->triangles, file.meshes[0].mesh->triangles);
    EXPECT_TRUE(again.objects[0].meshes[0].X_WM.isApprox(inl.meshes[0].X_WM, 1e-12));
    EXPECT_TRUE(again.objects[2].planes[0].coef.isApprox(floor.planes[0].coef, 1e-12));
    EXPECT_TRUE(again.objects[2].planes[0].X_WP.isApprox(floor.planes[0].X_WP, 1e-12));
}

TEST(SceneMeshes, ErrorsNameTheFileAndTheField)
{
    const std::string dir = tempDir();
    const std::string pose = "{position: [0, 0, 0], orientation: [0, 0, 0, 1]}";
    auto doc = [&](const std::string &obj) { return "world:\n  collision_objects:\n    - {id: A, " + obj + "}\n"; };
    const std::string tri = "vertices: [[0, 0, 0], [1, 0, 0], [0, 1, 0]]";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {doc("meshes: [{" + tri + ", triangles: [[0, 1, 3]]}], mesh_poses: [" + pose + "]"),
         "s.yaml: world.collision_objects\\[0\\].meshes\\[0\\].triangles\\[0\\]\\[2\\]: vertex index 3 out of range"},
        {doc("meshes: [{" + tri + ", triangles: [{vertex_indices: [0, 1]}]}], mesh_poses: [" + pose + "]"),
         "meshes\\[0\\].triangles\\[0\\].vertex_indices: expected 3 vertex indices, got 2"},
        {doc("meshes: [{" + tri + ", triangles: [[0, 1, 1.5]]}], mesh_poses: [" + pose + "]"),
         "triangles\\[0\\]\\[2\\]: expected a vertex index"},
        {doc("meshes: [{vertices: [[0, 0, .nan], [1, 0, 0], [0, 1, 0]], triangles: [[0, 1, 2]]}], mesh_poses: [" + pose +
             "]"),
         "meshes\\[0\\].vertices\\[0\\]\\[2\\]: must be finite"},
        {doc("meshes: [{vertices: [], triangles: []}], mesh_poses: [" + pose + "]"),
         "s.yaml: world.collision_objects\\[0\\].meshes\\[0\\]: empty mesh"},
        {doc("meshes: [{" + tri + ", triangles: [[0, 1, 2]]}]"), "world.collision_objects\\[0\\].mesh_poses: missing"},
        {doc("meshes: [{" + tri + ", triangles: [[0, 1, 2]]}], mesh_poses: [" + pose + ", " + pose + "]"),
         "mesh_poses: expected 1 poses \\(one per mesh\\), got 2"},
        {doc("meshes: [{mesh_file: nowhere.obj}], mesh_poses: [" + pose + "]"),
         "s.yaml: world.collision_objects\\[0\\].meshes\\[0\\].mesh_file: .*nowhere\\.obj: cannot open mesh file"},
        {doc("meshes: [{mesh_file: x.obj, scale: [1, 0, 1]}], mesh_poses: [" + pose + "]"),
         "meshes\\[0\\].scale: every component must be > 0"},
        {doc("meshes: [{mesh_file: x.obj, " + tri + "}], mesh_poses: [" + pose + "]"),
         "meshes\\[0\\]: give one of mesh_file, points_file, or vertices and triangles"},
        {doc("meshes: [{" + tri + ", triangles: [[0, 1, 2]], scale: [1, 1, 1]}], mesh_poses: [" + pose + "]"),
         "meshes\\[0\\].scale: only allowed with mesh_file"},
        {doc("meshes: [{" + tri + ", triangle: [[0, 1, 2]]}], mesh_poses: [" + pose + "]"),
         "meshes\\[0\\]: unknown key 'triangle'"},
        {doc("planes: [{coef: [0, 0, 0, 1]}], plane_poses: [" + pose + "]"),
         "planes\\[0\\].coef: the normal \\(a, b, c\\) must not be zero"},
        {doc("planes: [{coef: [0, 0, 1]}], plane_poses: [" + pose + "]"), "planes\\[0\\].coef: expected 4 values"},
        {doc("planes: [{coef: [0, 0, 1, 0]}]"), "plane_poses: missing"},
    };
    for (const auto &[text, pattern] : cases)
    {
        SCOPED_TRACE(text);
        EXPECT_ERROR_MATCHES(parseScene(text, dir + "/s.yaml"), pattern);
    }
}

// ---- collision geometry ----

namespace
{
    struct MeshVsPrimitive
    {
        RobotModelPtr model;
        CollisionScenePtr primitive, mesh;

        /** The same obstacles twice: \a boxes as primitives, and as meshes (kind Mesh) or one box replaced by a plane
            (\a plane >= 0: box \a plane is a slab whose top face is the plane). */
        MeshVsPrimitive(const std::vector<std::pair<Eigen::Vector3d, Eigen::Isometry3d>> &boxes, int plane = -1)
        {
            RobotModelOptions opt;
            opt.X_WB = BasePose{0.2, 0, 0.5, 0}.toIsometry();
            model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf(), opt);
            std::vector<SceneObject> a, b;
            for (std::size_t i = 0; i < boxes.size(); ++i)
            {
                SceneObject p;
                p.id = "box" + std::to_string(i);
                p.primitives.push_back({ShapeSpec{ShapeType::Box, {boxes[i].first.x(), boxes[i].first.y(),
                                                                   boxes[i].first.z()}},
                                        boxes[i].second});
                a.push_back(p);
                SceneObject m;
                m.id = p.id;
                if (static_cast<int>(i) == plane)
                {
                    ScenePlane pl;
                    pl.coef = Eigen::Vector4d(0, 0, 1, -boxes[i].first.z() / 2);  // the box's top face, in its frame
                    pl.X_WP = boxes[i].second;
                    m.planes.push_back(pl);
                }
                else
                {
                    SceneMesh sm;
                    sm.mesh = std::make_shared<const TriangleMesh>(boxMesh(boxes[i].first));
                    sm.X_WM = boxes[i].second;
                    m.meshes.push_back(sm);
                }
                b.push_back(m);
            }
            CollisionSceneOptions o;
            o.selfCollisionSamples = 0;
            primitive = std::make_shared<CollisionScene>(model, a, o);
            mesh = std::make_shared<CollisionScene>(model, b, o);
        }
    };

    Eigen::Isometry3d pose(const Eigen::Vector3d &p, double yaw = 0.0)
    {
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        X.translation() = p;
        return X;
    }

    /** Over random arm states: collision yes/no equal, and the clearance within 1e-6 m when free. */
    void expectSameCollisions(const MeshVsPrimitive &f, int samples, int &collisions, int &near)
    {
        CollisionData da(*f.primitive), db(*f.mesh);
        // FCL's default GJK stops at 1e-6 m; the comparison needs both answers tighter than that
        for (CollisionData *d : {&da, &db})
        {
            d->distanceRequest.gjk_solver_type = fcl::GST_INDEP;
            d->distanceRequest.distance_tolerance = 1e-10;
        }
        ompl::RNG rng(7);
        const Eigen::VectorXd hand = f.model->openHand();
        collisions = 0;
        near = 0;
        for (int s = 0; s < samples; ++s)
        {
            ArmVector q;
            for (int i = 0; i < kArmDof; ++i)
                q[i] = rng.uniformReal(f.model->armLower()[i], f.model->armUpper()[i]);
            CollisionReport ra, rb;
            const bool ca = inCollision(*f.primitive, da, q, hand, &ra);
            const bool cb = inCollision(*f.mesh, db, q, hand, &rb);
            const bool selfA = ca && ra.selfCollision;
            if (selfA)
                continue;  // the self pairs are the same; only the obstacle answer is compared
            ASSERT_EQ(ca, cb) << "state " << s << ": " << ra.describe(*f.primitive) << " / " << rb.describe(*f.mesh);
            collisions += ca;
            const double da_ = obstacleClearance(*f.primitive, da, q, hand);
            const double db_ = obstacleClearance(*f.mesh, db, q, hand);
            if (da_ > 0.0)
            {
                EXPECT_NEAR(da_, db_, 1e-6) << "state " << s;
                near += da_ < 0.15;
            }
            else
                EXPECT_LE(db_, 0.0) << "state " << s;
        }
    }
}  // namespace

TEST(MeshCollision, MeshBoxCollidesAndMeasuresLikeThePrimitiveBox)
{
    // a thin plate and a slim post in front of the arm (too thin for a link to lie wholly inside them: a mesh is its
    // surface), rotated about z
    const MeshVsPrimitive f({{Eigen::Vector3d(0.5, 0.6, 0.01), pose({0.8, 0.0, 0.95}, 0.3)},
                             {Eigen::Vector3d(0.015, 0.015, 0.8), pose({0.6, -0.35, 0.9}, -0.5)}});
    const auto &objs = f.mesh->objectGeometries();
    ASSERT_EQ(objs.size(), 2u);
    EXPECT_EQ(objs[0].kind, ObjectGeometryKind::Mesh);
    EXPECT_TRUE(objs[0].X_WS.isApprox(f.primitive->objectGeometries()[0].X_WS, 1e-12));
    EXPECT_LT((objs[0].halfExtents - f.primitive->objectGeometries()[0].halfExtents).norm(), 1e-12);
    int collisions = 0, near = 0;
    expectSameCollisions(f, 600, collisions, near);
    EXPECT_GE(collisions, 20);  // the comparison covered both answers
    EXPECT_GE(near, 20);
}

TEST(MeshCollision, PlaneCollidesAndMeasuresLikeAThickBoxBelowIt)
{
    // a floor 0.2 m below the base, tilted a little, against a 6 m x 6 m x 1 m box with the same top face
    Eigen::Isometry3d X = pose({0.2, 0.0, -0.5});
    X.linear() = Eigen::AngleAxisd(0.15, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
    X.translation() = Eigen::Vector3d(0.6, 0.0, 0.3) - X.linear() * Eigen::Vector3d(0, 0, 0.5);
    const MeshVsPrimitive f({{Eigen::Vector3d(6, 6, 1), X}}, 0);
    ASSERT_EQ(f.mesh->objectGeometries().size(), 1u);
    EXPECT_EQ(f.mesh->objectGeometries()[0].kind, ObjectGeometryKind::Plane);
    int collisions = 0, near = 0;
    expectSameCollisions(f, 600, collisions, near);
    EXPECT_GE(collisions, 20);
    EXPECT_GE(near, 20);
}

TEST(MeshCollision, BadMeshesAndPlanesBuiltInCodeThrow)
{
    RobotModelOptions opt;
    const RobotModelPtr model = RobotModel::fromUrdfFile(ompl_grasp_test::robotUrdf(), opt);
    CollisionSceneOptions o;
    o.selfCollisionSamples = 0;
    SceneObject obj;
    obj.id = "M";
    auto bad = std::make_shared<TriangleMesh>(boxMesh({1, 1, 1}));
    bad->vertices[0].x() = std::nan("");
    obj.meshes.push_back({bad, Eigen::Isometry3d::Identity(), "", Eigen::Vector3d::Ones()});
    EXPECT_ERROR_MATCHES(CollisionScene(model, {obj}, o), "object 'M' mesh 0 has a non-finite vertex");
    auto range = std::make_shared<TriangleMesh>(boxMesh({1, 1, 1}));
    range->triangles[3][2] = 8;
    obj.meshes[0].mesh = range;
    EXPECT_ERROR_MATCHES(CollisionScene(model, {obj}, o), "object 'M' mesh 0 has a vertex index out of range");
    obj.meshes.clear();
    ScenePlane plane;
    plane.coef = Eigen::Vector4d(0, 0, 0, 1);
    obj.planes.push_back(plane);
    EXPECT_ERROR_MATCHES(CollisionScene(model, {obj}, o), "object 'M' plane 0: coefficients and pose must be finite");
}

TEST(MeshCollision, CopiesShareTheBvh)
{
    const MeshVsPrimitive f({{Eigen::Vector3d(0.5, 0.6, 0.03), pose({0.8, 0.0, 0.95})}});
    const auto copy = f.mesh->withObjectMode("box0", ObjectMode::Ignored);
    EXPECT_EQ(copy->objectGeometries()[0].geometry.get(), f.mesh->objectGeometries()[0].geometry.get());
}

TEST(PointCloudHull, ConvexHullMeshIsClosedAndOutward)
{
    // the 8 corners of a 0.2 x 0.1 x 0.3 box and points inside it: the hull is the box
    std::vector<Eigen::Vector3d> points;
    for (int k = 0; k < 8; ++k)
        points.push_back(corner(k, Eigen::Vector3d(0.1, 0.05, 0.15)));
    ompl::RNG rng(5);
    for (int i = 0; i < 50; ++i)
        points.emplace_back(rng.uniformReal(-0.09, 0.09), rng.uniformReal(-0.04, 0.04), rng.uniformReal(-0.1, 0.1));
    const TriangleMesh hull = convexHullMesh(points, "cloud");
    EXPECT_EQ(hull.vertices.size(), 8u);  // only the corners are hull vertices
    EXPECT_NEAR(meshSignedVolume(hull), 0.2 * 0.1 * 0.3, 1e-12);  // outward winding: positive volume
    // a random cloud: every point inside or on every (outward) triangle plane of its hull
    std::vector<Eigen::Vector3d> cloud;
    for (int i = 0; i < 500; ++i)
        cloud.emplace_back(rng.gaussian(0.0, 0.03), rng.gaussian(0.0, 0.02), rng.gaussian(0.0, 0.05));
    const TriangleMesh h = convexHullMesh(cloud, "cloud");
    for (const Eigen::Vector3i &t : h.triangles)
    {
        const Eigen::Vector3d &a = h.vertices[t[0]], &b = h.vertices[t[1]], &c = h.vertices[t[2]];
        const Eigen::Vector3d n = (b - a).cross(c - a);
        ASSERT_GT(n.norm(), 0.0);
        for (const Eigen::Vector3d &p : cloud)
            ASSERT_LE(n.normalized().dot(p - a), 1e-9);
    }
    std::vector<Eigen::Vector3d> flat = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.5, 0}};
    EXPECT_ERROR_MATCHES(convexHullMesh(flat, "flat.xyz"), "^flat\\.xyz: the points span no volume");
    EXPECT_ERROR_MATCHES(convexHullMesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, "three"),
                         "^three: 3 points, a convex hull needs at least 4");
    points[3].x() = std::nan("");
    EXPECT_ERROR_MATCHES(convexHullMesh(points, "nan"), "^nan: point 3 is not finite");
}

TEST(PointCloudHull, SceneTakesAPointsFileAsItsHull)
{
    const std::string dir = tempDir();
    std::ostringstream xyz;
    for (int k = 0; k < 8; ++k)
        xyz << corner(k, Eigen::Vector3d(0.03, 0.02, 0.05)).transpose() << "\n";
    xyz << "0 0 0\n";
    write(dir, "box.xyz", xyz.str());
    write(dir, "flat.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 0\n");
    auto scene = [&](const std::string &meshLine) {
        return "world:\n  collision_objects:\n    - id: Scan\n      meshes:\n        - " + meshLine +
               "\n      mesh_poses:\n        - position: [1, 0, 0.5]\n          orientation: [0, 0, 0, 1]\n";
    };
    const Scene s = loadScene(write(dir, "ok.yaml", scene("{points_file: box.xyz, scale: [2, 1, 1]}")));
    ASSERT_EQ(s.objects[0].meshes.size(), 1u);
    EXPECT_NEAR(meshSignedVolume(*s.objects[0].meshes[0].mesh), 0.12 * 0.04 * 0.1, 1e-12);
    EXPECT_NE(s.objects[0].meshes[0].sourceFile.find("box.xyz"), std::string::npos);
    EXPECT_TRUE(s.objects[0].meshes[0].convexHull);  // collides as a convex polyhedron (CollisionScene)
    EXPECT_ERROR_MATCHES(loadScene(write(dir, "flat.yaml", scene("{points_file: flat.xyz}"))),
                         "flat\\.yaml.*meshes\\[0\\]\\.points_file.*span no volume");
    EXPECT_ERROR_MATCHES(loadScene(write(dir, "none.yaml", scene("{points_file: absent.ply}"))),
                         "none\\.yaml.*points_file.*absent\\.ply: cannot open point cloud file");
    EXPECT_ERROR_MATCHES(loadScene(write(dir, "both.yaml", scene("{points_file: box.xyz, mesh_file: box.obj}"))),
                         "both\\.yaml.*give one of mesh_file, points_file");
}
