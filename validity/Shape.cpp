#include "ompl_grasp/validity/Shape.h"

#include <algorithm>
#include <cmath>

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cone.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/ellipsoid.h>
#include <fcl/geometry/shape/sphere.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/validity/Mesh.h"

namespace ompl_grasp
{
    std::shared_ptr<fcl::CollisionGeometry<double>> createCollisionGeometry(const ShapeSpec &shape,
                                                                             int frustumSegments)
    {
        shape.validate();
        const auto &d = shape.dimensions;
        switch (shape.type)
        {
            case ShapeType::Box:
                return std::make_shared<fcl::Boxd>(d[0], d[1], d[2]);
            case ShapeType::Sphere:
                return std::make_shared<fcl::Sphered>(d[0]);
            case ShapeType::Cylinder:
                return std::make_shared<fcl::Cylinderd>(d[1], d[0]);
            case ShapeType::Cone:
                return std::make_shared<fcl::Coned>(d[1], d[0]);
            case ShapeType::Ellipsoid:
                return std::make_shared<fcl::Ellipsoidd>(d[0], d[1], d[2]);
            case ShapeType::Capsule:
                return std::make_shared<fcl::Capsuled>(d[1], d[0]);
            case ShapeType::TruncatedCone:
            {
                if (frustumSegments < 3)
                    throwError("createCollisionGeometry: frustumSegments must be >= 3, got ", frustumSegments);
                const double h = d[0], rb = d[1], rt = d[2];
                const int n = frustumSegments;
                auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
                auto faces = std::make_shared<std::vector<int>>();
                const bool apex = rt == 0.0;
                for (int k = 0; k < n; ++k)
                {
                    const double a = 2.0 * M_PI * k / n;
                    vertices->emplace_back(rb * std::cos(a), rb * std::sin(a), -h / 2);
                }
                if (apex)
                    vertices->emplace_back(0.0, 0.0, h / 2);
                else
                    for (int k = 0; k < n; ++k)
                    {
                        const double a = 2.0 * M_PI * k / n;
                        vertices->emplace_back(rt * std::cos(a), rt * std::sin(a), h / 2);
                    }
                int numFaces = 0;
                // bottom face (normal -z): vertices clockwise seen from +z = counter-clockwise from outside
                faces->push_back(n);
                for (int k = n - 1; k >= 0; --k)
                    faces->push_back(k);
                ++numFaces;
                if (apex)
                {
                    for (int k = 0; k < n; ++k)
                    {
                        faces->insert(faces->end(), {3, k, (k + 1) % n, n});
                        ++numFaces;
                    }
                }
                else
                {
                    faces->push_back(n);
                    for (int k = 0; k < n; ++k)
                        faces->push_back(n + k);
                    ++numFaces;
                    for (int k = 0; k < n; ++k)
                    {
                        const int k1 = (k + 1) % n;
                        faces->insert(faces->end(), {4, k, k1, n + k1, n + k});
                        ++numFaces;
                    }
                }
                return std::make_shared<fcl::Convexd>(vertices, numFaces, faces);
            }
            case ShapeType::ConvexPolyhedron:
                return createConvexGeometry(convexHullMesh(shape.vertices, "createCollisionGeometry"));
        }
        throwError("createCollisionGeometry: unknown shape type");
    }

    std::shared_ptr<fcl::CollisionGeometry<double>> createConvexGeometry(const TriangleMesh &hull)
    {
        if (hull.vertices.size() < 4 || hull.triangles.empty())
            throwError("createConvexGeometry: a convex hull needs at least 4 vertices and a triangle");
        auto vertices = std::make_shared<std::vector<fcl::Vector3d>>(hull.vertices.begin(), hull.vertices.end());
        auto faces = std::make_shared<std::vector<int>>();
        for (const Eigen::Vector3i &t : hull.triangles)
            faces->insert(faces->end(), {3, t[0], t[1], t[2]});
        return std::make_shared<fcl::Convex<double>>(vertices, static_cast<int>(hull.triangles.size()), faces);
    }
}  // namespace ompl_grasp
