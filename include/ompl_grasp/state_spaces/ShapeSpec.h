/* ompl_grasp: description of a primitive shape (robot links and scene objects), shared by the model and validity
   layers. */
#ifndef OMPL_GRASP_STATE_SPACES_SHAPE_SPEC_H
#define OMPL_GRASP_STATE_SPACES_SHAPE_SPEC_H

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ompl_grasp
{
    /** \brief The primitive shape types a scene may contain.

        The first four are MoveIt's shape_msgs/SolidPrimitive types; the last three are
        ompl_grasp extensions (accepted in scene YAML under the names given by shapeTypeName()). */
    enum class ShapeType
    {
        Box,           ///< dimensions [x, y, z]: full side lengths (m), centred at the origin
        Sphere,        ///< dimensions [radius]
        Cylinder,      ///< dimensions [height, radius]: axis along local z, centred at the origin
        Cone,          ///< dimensions [height, radius]: axis along z, base at z = -h/2, apex at z = +h/2
        Ellipsoid,     ///< dimensions [a, b, c]: semi-axes along x, y, z
        Capsule,       ///< dimensions [length, radius]: length of the cylindrical part along z (FCL convention), total height length + 2 radius
        TruncatedCone  ///< dimensions [height, bottomRadius, topRadius]: base (bottomRadius) at z = -h/2, top at z = +h/2
    };

    /** \brief Scene-file name of a shape type ("box", "sphere", "cylinder", "cone", "ellipsoid", "capsule",
        "truncated_cone"). */
    const char *shapeTypeName(ShapeType type);

    /** \brief Parse a scene-file shape name; returns false if \a name is unknown. */
    bool shapeTypeFromName(const std::string &name, ShapeType &type);

    /** \brief Number of dimensions a shape type takes (3, 1, 2, 2, 3, 2, 3). */
    std::size_t shapeDimensionCount(ShapeType type);

    /** \brief A primitive shape in its own frame S (see ShapeType for the frame conventions). Units: m. */
    struct ShapeSpec
    {
        ShapeType type = ShapeType::Box;
        std::vector<double> dimensions;

        /** \brief Throws ompl_grasp::Error (prefixed by \a context, e.g. "file.yaml: field") when the
            dimension count is wrong or a dimension is NaN, infinite or not > 0 (exception: a truncated
            cone's top radius may be 0). */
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
