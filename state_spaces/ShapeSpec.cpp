#include "ompl_grasp/state_spaces/ShapeSpec.h"

#include <algorithm>
#include <cmath>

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
