/* ompl_grasp: description of a primitive shape (robot links and scene objects), shared by the model and validity
   layers. */
#ifndef OMPL_GRASP_STATE_SPACES_SHAPE_SPEC_H
#define OMPL_GRASP_STATE_SPACES_SHAPE_SPEC_H

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace ompl_grasp
{
    /** \brief The primitive shape types a scene may contain.

        The first four are MoveIt's shape_msgs/SolidPrimitive types; the others are ompl_grasp extensions
        (accepted in scene YAML under the names given by shapeTypeName()). */
    enum class ShapeType
    {
        Box,           ///< dimensions [x, y, z]: full side lengths (m), centred at the origin
        Sphere,        ///< dimensions [radius]
        Cylinder,      ///< dimensions [height, radius]: axis along local z, centred at the origin
        Cone,          ///< dimensions [height, radius]: axis along z, base at z = -h/2, apex at z = +h/2
        Ellipsoid,     ///< dimensions [a, b, c]: semi-axes along x, y, z
        Capsule,       ///< dimensions [length, radius]: length of the cylindrical part along z (FCL convention), total height length + 2 radius
        TruncatedCone,  ///< dimensions [height, bottomRadius, topRadius]: base (bottomRadius) at z = -h/2, top at z = +h/2
        ConvexPolyhedron  ///< no dimensions; ShapeSpec::vertices in S, the shape is their convex hull
    };

    /** \brief Number of primitive categories fitted by the abstraction (Box ... TruncatedCone: every type but
        ConvexPolyhedron, which is the hull itself). */
    constexpr std::size_t kPrimitiveCategoryCount = 7;

    /** \brief Most vertices a convex polyhedron spec may have (larger hulls are simplified by the caller). */
    constexpr std::size_t kMaxPolyhedronVertices = 20000;

    /** \brief Scene-file name of a shape type ("box", "sphere", "cylinder", "cone", "ellipsoid", "capsule",
        "truncated_cone", "convex_polyhedron"). */
    const char *shapeTypeName(ShapeType type);

    /** \brief Parse a scene-file shape name; returns false if \a name is unknown. */
    bool shapeTypeFromName(const std::string &name, ShapeType &type);

    /** \brief Number of dimensions a shape type takes (3, 1, 2, 2, 3, 2, 3, 0). */
    std::size_t shapeDimensionCount(ShapeType type);

    /** \brief A primitive shape in its own frame S (see ShapeType for the frame conventions). Units: m. */
    struct ShapeSpec
    {
        ShapeSpec() = default;
        /** \brief A primitive of \a type with \a dimensions (see ShapeType). */
        ShapeSpec(ShapeType type, std::vector<double> dimensions) : type(type), dimensions(std::move(dimensions))
        {
        }

        ShapeType type = ShapeType::Box;
        std::vector<double> dimensions;
        /** \brief ConvexPolyhedron only: the points whose convex hull is the shape (in S, m); empty otherwise. */
        std::vector<Eigen::Vector3d> vertices;

        /** \brief Throws ompl_grasp::Error (prefixed by \a context, e.g. "file.yaml: field") when the
            dimension count is wrong or a dimension is NaN, infinite or not > 0 (exception: a truncated
            cone's top radius may be 0); for a convex polyhedron when it has dimensions, fewer than 4 or more
            than kMaxPolyhedronVertices vertices, a non-finite vertex, or vertices that span no volume
            (collinear or coplanar). */
        void validate(const std::string &context = "shape") const;
    };

    /** \brief Radius of the smallest origin-centred sphere containing the shape (m). */
    double boundingRadius(const ShapeSpec &shape);

    /** \brief Half side lengths (m) of the axis-aligned box in the shape's frame S that contains the shape (all
        shapes are centred at the origin of S; the frustum's FCL polygon is inscribed in its circles, so it is
        contained too). Throws ompl_grasp::Error for invalid specs. */
    Eigen::Vector3d shapeHalfExtents(const ShapeSpec &shape);
}  // namespace ompl_grasp

#endif
