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
            {ShapeType::TruncatedCone, "truncated_cone", 3}, {ShapeType::ConvexPolyhedron, "convex_polyhedron", 0},
        };

        /* Throws unless the vertices of a convex polyhedron spec span a volume (4 affinely independent points,
           relative to the spread of the points). */
        void validateVertices(const std::vector<Eigen::Vector3d> &v, const std::string &context)
        {
            if (v.size() < 4 || v.size() > kMaxPolyhedronVertices)
                throwError(context, ": convex_polyhedron needs 4 to ", kMaxPolyhedronVertices, " vertices, got ",
                           v.size());
            for (std::size_t i = 0; i < v.size(); ++i)
                if (!v[i].allFinite())
                    throwError(context, ": convex_polyhedron vertex [", i, "] is not finite");
            // the farthest point from v[0], then the farthest from that line, then from that plane
            std::size_t a = 0;
            for (std::size_t i = 1; i < v.size(); ++i)
                if ((v[i] - v[0]).squaredNorm() > (v[a] - v[0]).squaredNorm())
                    a = i;
            const Eigen::Vector3d e = v[a] - v[0];
            const double size = e.norm();
            if (!(size > 0.0))
                throwError(context, ": convex_polyhedron vertices are all the same point");
            const Eigen::Vector3d u = e / size;
            std::size_t b = 0;
            double offLine = 0.0;
            for (std::size_t i = 0; i < v.size(); ++i)
            {
                const double d = (v[i] - v[0]).cross(u).norm();
                if (d > offLine)
                    offLine = d, b = i;
            }
            if (offLine <= 1e-9 * size)
                throwError(context, ": convex_polyhedron vertices are collinear (they span no volume)");
            const Eigen::Vector3d n = u.cross(v[b] - v[0]).normalized();
            double depth = 0.0;
            for (const Eigen::Vector3d &p : v)
                depth = std::max(depth, std::abs(n.dot(p - v[0])));
            if (depth <= 1e-9 * size)
                throwError(context, ": convex_polyhedron vertices are coplanar (they span no volume)");
        }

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
        if (type == ShapeType::ConvexPolyhedron)
        {
            if (!dimensions.empty())
                throwError(context, ": convex_polyhedron takes vertices, not dimensions (got ", dimensions.size(),
                           ")");
            validateVertices(vertices, context);
            return;
        }
        if (!vertices.empty())
            throwError(context, ": ", shapeTypeName(type), " takes dimensions, not vertices");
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
            case ShapeType::ConvexPolyhedron:
            {
                double r = 0.0;
                for (const Eigen::Vector3d &v : shape.vertices)
                    r = std::max(r, v.norm());
                return r;
            }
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
            case ShapeType::ConvexPolyhedron:
            {
                Eigen::Vector3d e = Eigen::Vector3d::Zero();
                for (const Eigen::Vector3d &v : shape.vertices)
                    e = e.cwiseMax(v.cwiseAbs());
                return e;
            }
        }
        return Eigen::Vector3d::Constant(boundingRadius(shape));
    }
}  // namespace ompl_grasp
