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

namespace ompl_grasp
{
    namespace
    {
        struct ShapeInfo
        {
            ShapeType type;
            const char *name;
            std::size_t dims;
        };
        constexpr ShapeInfo kShapes[] = {
            {ShapeType::Box, "box", 3},           {ShapeType::Sphere, "sphere", 1},
            {ShapeType::Cylinder, "cylinder", 2}, {ShapeType::Cone, "cone", 2},
            {ShapeType::Ellipsoid, "ellipsoid", 3}, {ShapeType::Capsule, "capsule", 2},
            {ShapeType::TruncatedCone, "truncated_cone", 3},
        };

        const ShapeInfo &info(ShapeType type)
        {
            for (const auto &s : kShapes)
                if (s.type == type)
                    return s;
            throwError("unknown shape type ", static_cast<int>(type));
        }
    }  // namespace

    const char *shapeTypeName(ShapeType type)
    {
        return info(type).name;
    }

    bool shapeTypeFromName(const std::string &name, ShapeType &type)
    {
        for (const auto &s : kShapes)
            if (name == s.name)
            {
                type = s.type;
                return true;
            }
        return false;
    }

    std::size_t shapeDimensionCount(ShapeType type)
    {
        return info(type).dims;
    }

    void ShapeSpec::validate(const std::string &context) const
    {
        const std::size_t expected = shapeDimensionCount(type);
        if (dimensions.size() != expected)
            throwError(context, ": ", shapeTypeName(type), " expects ", expected, " dimensions, got ",
                       dimensions.size());
        for (std::size_t i = 0; i < dimensions.size(); ++i)
        {
            const double d = dimensions[i];
            const bool mayBeZero = type == ShapeType::TruncatedCone && i == 2;
            if (!std::isfinite(d) || d < 0.0 || (d == 0.0 && !mayBeZero))
                throwError(context, ": ", shapeTypeName(type), " dimension [", i, "] must be a finite value > 0",
                           mayBeZero ? " (>= 0 allowed for the top radius)" : "", ", got ", d);
        }
    }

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
        }
        throwError("createCollisionGeometry: unknown shape type");
    }

    double boundingRadius(const ShapeSpec &shape)
    {
        shape.validate();
        const auto &d = shape.dimensions;
        switch (shape.type)
        {
            case ShapeType::Box:
                return 0.5 * std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            case ShapeType::Sphere:
                return d[0];
            case ShapeType::Cylinder:
            case ShapeType::Cone:
                return std::hypot(0.5 * d[0], d[1]);
            case ShapeType::Ellipsoid:
                return std::max(d[0], std::max(d[1], d[2]));
            case ShapeType::Capsule:
                return 0.5 * d[0] + d[1];
            case ShapeType::TruncatedCone:
                return std::hypot(0.5 * d[0], std::max(d[1], d[2]));
        }
        return 0.0;
    }

    Eigen::Vector3d shapeHalfExtents(const ShapeSpec &shape)
    {
        shape.validate();
        const auto &d = shape.dimensions;
        switch (shape.type)
        {
            case ShapeType::Box:
                return 0.5 * Eigen::Vector3d(d[0], d[1], d[2]);
            case ShapeType::Sphere:
                return Eigen::Vector3d::Constant(d[0]);
            case ShapeType::Cylinder:
            case ShapeType::Cone:
                return Eigen::Vector3d(d[1], d[1], 0.5 * d[0]);
            case ShapeType::Ellipsoid:
                return Eigen::Vector3d(d[0], d[1], d[2]);
            case ShapeType::Capsule:
                return Eigen::Vector3d(d[1], d[1], 0.5 * d[0] + d[1]);
            case ShapeType::TruncatedCone:
            {
                const double r = std::max(d[1], d[2]);
                return Eigen::Vector3d(r, r, 0.5 * d[0]);
            }
        }
        return Eigen::Vector3d::Constant(boundingRadius(shape));
    }
}  // namespace ompl_grasp
