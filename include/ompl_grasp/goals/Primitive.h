/* ompl_grasp: convex primitive shapes with exact surface queries and area-uniform sampling. */
#ifndef OMPL_GRASP_GOALS_PRIMITIVE_H
#define OMPL_GRASP_GOALS_PRIMITIVE_H

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/validity/Shape.h"

namespace ompl_grasp
{
    class Primitive;

    /** \brief Shared pointer to an immutable primitive (primitives are never modified after creation). */
    using PrimitivePtr = std::shared_ptr<const Primitive>;

    /** \brief A unit vector drawn uniformly over the sphere from \a rng (z uniform in [-1, 1], azimuth uniform;
        two draws, same rng state, same vector). */
    Eigen::Vector3d sampleUnitVector(ompl::RNG &rng);

    /** \brief A convex primitive shape (Yamanobe & Nagata's categories) in its own frame O, the frame of its
        ShapeSpec (see ShapeType for the conventions: centred at the origin, axis of revolution along z).
        The scene supplies X_WO.

        All queries are const, allocate nothing and touch no shared mutable state, so one instance may be
        queried from any number of threads. Units: metres. Mass properties assume uniform density.

        Query semantics, for every subclass:
        - signedDistance() is < 0 inside, 0 on the surface, > 0 outside. It is exact (up to rounding) for
          every shape; for the ellipsoid it comes from the iterative closest point (absolute error below
          1e-12 m for objects up to a few metres; see EllipsoidPrimitive).
        - closestSurfacePoint() returns the exact nearest surface point for query points inside and
          outside (inside: nearest point of the boundary). Where several surface points are equally near
          (e.g. the centre of a sphere, a point on the axis of a cylinder, a point equidistant from two box
          faces) one of them is returned deterministically.
        - Normals are outward unit vectors. On an edge or a vertex (box edges and corners, the rims of
          cylinders, cones and frusta, the cone apex) the normal is not unique: for a query point outside
          the shape (farther than 1e-10 relative to the shape size) the returned normal is the direction
          from the surface point to the query point (it lies in the normal cone); for points on the
          surface it is the normalised mean of the adjacent faces' normals (for the cone apex: the axis). */
    class Primitive
    {
    public:
        virtual ~Primitive() = default;

        Primitive(const Primitive &) = delete;
        Primitive &operator=(const Primitive &) = delete;

        /** \brief Create the primitive described by \a spec. Throws ompl_grasp::Error (message naming the
            dimension) if the spec is invalid (see ShapeSpec::validate). A TruncatedCone spec with a top
            radius of 0 yields a TruncatedConePrimitive whose top is an apex. */
        static PrimitivePtr create(const ShapeSpec &spec);

        /** \brief The shape description this primitive was created from. */
        const ShapeSpec &spec() const
        {
            return spec_;
        }

        /** \brief The shape type (same as spec().type). */
        ShapeType type() const
        {
            return spec_.type;
        }

        /** \brief FCL geometry of the shape in frame O (from createCollisionGeometry()). Exact for all shapes
            except the truncated cone, which FCL represents as a convex polyhedron with 32 side faces
            inscribed in the exact frustum (radial error <= 0.5 % of the radius). */
        const std::shared_ptr<fcl::CollisionGeometry<double>> &collisionGeometry() const
        {
            return geometry_;
        }

        /** \brief Centre of mass p_OCm for uniform density (m). The origin except for cones (z = -h/4) and
            truncated cones (z = h (rt^2 - rb^2) / (4 (rb^2 + rb rt + rt^2)), i.e. h (rb^2 + 2 rb rt + 3 rt^2) /
            (4 (rb^2 + rb rt + rt^2)) above the base). */
        const Eigen::Vector3d &centerOfMass() const
        {
            return com_;
        }

        /** \brief Maximum distance of the surface from the centre of mass (m); the torque scale of grasp
            wrenches (GraspIt's convention). Every surface point is at most this far from centerOfMass(). */
        double characteristicLength() const
        {
            return characteristicLength_;
        }

        /** \brief Volume (m^3). */
        double volume() const
        {
            return volume_;
        }

        /** \brief Surface area (m^2); for the ellipsoid evaluated in closed form with incomplete elliptic
            integrals (Legendre's formula). */
        double surfaceArea() const
        {
            return surfaceArea_;
        }

        /** \brief Radius of the smallest sphere centred at the origin of O that contains the shape (m). */
        double boundingRadius() const
        {
            return boundingRadius_;
        }

        /** \brief Signed distance of the point p_O (in O, m) from the surface: < 0 inside, > 0 outside. */
        virtual double signedDistance(const Eigen::Vector3d &p_O) const = 0;

        /** \brief A cheap lower bound on the distance of p_O from the shape (m): <= signedDistance() outside, <= 0
            inside. signedDistance() itself where that is closed-form, a separating-plane bound where it is
            iterative (the ellipsoid). */
        virtual double distanceLowerBound(const Eigen::Vector3d &p_O) const
        {
            return signedDistance(p_O);
        }

        /** \brief Nearest surface point to p_O (in O, m), for p_O inside or outside the shape.
            \param[out] normal_O (optional) outward unit normal at the returned point (see the class comment
            for edges and vertices). */
        virtual Eigen::Vector3d closestSurfacePoint(const Eigen::Vector3d &p_O,
                                                    Eigen::Vector3d *normal_O = nullptr) const = 0;

        /** \brief Outward unit normal (in O) at the surface point nearest to \a pSurface_O; for a point on the
            surface this is the normal at that point (normalised mean of the face normals on edges). */
        Eigen::Vector3d outwardNormal(const Eigen::Vector3d &pSurface_O) const;

        /** \brief A point on the surface (in O, m), drawn with uniform density per unit area using \a rng
            only (same rng state, same point). Faces/patches are chosen with probability proportional to their
            area, then a point uniformly within the patch.
            \param[out] normal_O (optional) outward unit normal at the point. */
        virtual Eigen::Vector3d sampleSurface(ompl::RNG &rng, Eigen::Vector3d *normal_O = nullptr) const = 0;

        /** \brief Human-readable description, e.g. "cylinder h=0.12 r=0.03" (m). */
        virtual std::string describe() const = 0;

    protected:
        /** \brief Validate \a spec (throws ompl_grasp::Error with \a context) and build the FCL geometry;
            subclasses then call setProperties(). */
        Primitive(ShapeSpec spec, const std::string &context);

        /** \brief Store the mass and size properties computed by the subclass. */
        void setProperties(const Eigen::Vector3d &com, double characteristicLength, double volume, double surfaceArea);

        /** \brief Absolute tolerance (m) under which a query point counts as lying on the surface, an edge or
            a vertex: 1e-10 times the bounding radius. */
        double surfaceTolerance() const
        {
            return surfaceTolerance_;
        }

    private:
        ShapeSpec spec_;
        std::shared_ptr<fcl::CollisionGeometry<double>> geometry_;
        Eigen::Vector3d com_{Eigen::Vector3d::Zero()};
        double characteristicLength_{0.0};
        double volume_{0.0};
        double surfaceArea_{0.0};
        double boundingRadius_{0.0};
        double surfaceTolerance_{0.0};
    };

    /** \brief Sphere of radius r centred at the origin. At the centre the closest point is (0, 0, r). */
    class SpherePrimitive final : public Primitive
    {
    public:
        /** \brief Sphere of \a radius (m, finite, > 0; throws ompl_grasp::Error otherwise). */
        explicit SpherePrimitive(double radius);

        /** \brief Radius (m). */
        double radius() const
        {
            return radius_;
        }

        double signedDistance(const Eigen::Vector3d &p_O) const override;
        Eigen::Vector3d closestSurfacePoint(const Eigen::Vector3d &p_O,
                                            Eigen::Vector3d *normal_O = nullptr) const override;
        Eigen::Vector3d sampleSurface(ompl::RNG &rng, Eigen::Vector3d *normal_O = nullptr) const override;
        std::string describe() const override;

    private:
        double radius_;
    };

    /** \brief Axis-aligned ellipsoid x^2/a^2 + y^2/b^2 + z^2/c^2 = 1.

        The closest point follows Eberly's reduction ("Distance from a point to an ellipse, an ellipsoid, or a
        hyperellipsoid", 2013): reduce to the first octant with the semi-axes sorted, handle points on the
        coordinate planes in closed form, and otherwise solve the monotone, convex secular equation for the
        Lagrange parameter (shifted so that it keeps full relative precision near interior points close to a
        coordinate plane) by geometric bisection down to a factor-2 bracket followed by monotone Newton steps
        (typically 5-10 evaluations, at most 200). The point is accurate to a few ulp: on the surface to
        1e-13 relative, and stationary ((p - q) parallel to the normal) to 1e-12 of the largest semi-axis
        (tested up to axis ratios of 2000). signedDistance is the distance to it, with the sign of the
        implicit function, so it shares that accuracy (about 1e-15 m for table-top objects).

        Surface sampling: rejection sampling. A proposal (u = cos(theta), phi) uniform on
        [-1, 1] x [0, 2 pi) (area-uniform for the unit sphere) is mapped to the ellipsoid and accepted with
        probability dA/dA_max, where dA = sqrt(b^2 c^2 (1-u^2) cos^2 phi + a^2 c^2 (1-u^2) sin^2 phi +
        a^2 b^2 u^2) is the ellipsoid's area element in (u, phi) and dA_max = max(bc, ac, ab). The expected
        number of proposals is dA_max / mean(dA) (about 1.3 for moderate ellipsoids); after 10000 rejections
        the last proposal is returned (probability negligible unless axis ratios exceed ~1e4). */
    class EllipsoidPrimitive final : public Primitive
    {
    public:
        /** \brief Ellipsoid with semi-axes \a a, \a b, \a c along x, y, z (m, finite, > 0). */
        EllipsoidPrimitive(double a, double b, double c);

        /** \brief Semi-axes (a, b, c) (m). */
        const Eigen::Vector3d &semiAxes() const
        {
            return semiAxes_;
        }

        double signedDistance(const Eigen::Vector3d &p_O) const override;
        /** \brief (s - 1) c with s = |p ./ semi-axes| and c the smallest semi-axis: the plane tangent to the
            ellipsoid at p / s separates p by (s - 1) (p / s) . n >= (s - 1) c (no iteration). */
        double distanceLowerBound(const Eigen::Vector3d &p_O) const override;
        Eigen::Vector3d closestSurfacePoint(const Eigen::Vector3d &p_O,
                                            Eigen::Vector3d *normal_O = nullptr) const override;
        Eigen::Vector3d sampleSurface(ompl::RNG &rng, Eigen::Vector3d *normal_O = nullptr) const override;
        std::string describe() const override;

        /** \brief Outward unit normal at a point \a p_O on the ellipsoid (the normalised gradient of the
            implicit function; \a p_O is not projected). */
        Eigen::Vector3d normalAt(const Eigen::Vector3d &p_O) const;

    private:
        Eigen::Vector3d semiAxes_;
        int order_[3];           // axis indices sorted by decreasing semi-axis
        double sorted_[3];       // semi-axes in that order
        double maxAreaElement_;  // max(bc, ac, ab) for rejection sampling
    };

    /** \brief Box with full side lengths (x, y, z), centred at the origin and axis-aligned. */
    class BoxPrimitive final : public Primitive
    {
    public:
        /** \brief Box with full side lengths \a x, \a y, \a z (m, finite, > 0). */
        BoxPrimitive(double x, double y, double z);

        /** \brief Half side lengths (m). */
        const Eigen::Vector3d &halfExtents() const
        {
            return halfExtents_;
        }

        double signedDistance(const Eigen::Vector3d &p_O) const override;
        Eigen::Vector3d closestSurfacePoint(const Eigen::Vector3d &p_O,
                                            Eigen::Vector3d *normal_O = nullptr) const override;
        Eigen::Vector3d sampleSurface(ompl::RNG &rng, Eigen::Vector3d *normal_O = nullptr) const override;
        std::string describe() const override;

    private:
        Eigen::Vector3d halfExtents_;
        double faceAreaCdf_[3];  // cumulative area of the face pairs (+-x, +-y, +-z), normalised to 1
    };

    /** \brief Capsule: a cylinder of length l and radius r along z (centred) closed by two hemispheres;
        total height l + 2 r (FCL convention). Points on the axis segment get the closest point in +x. */
    class CapsulePrimitive final : public Primitive
    {
    public:
        /** \brief Capsule with cylindrical \a length and \a radius (m, finite, > 0). */
        CapsulePrimitive(double length, double radius);

        /** \brief Length of the cylindrical part (m). */
        double length() const
        {
            return length_;
        }
        /** \brief Radius (m). */
        double radius() const
        {
            return radius_;
        }

        double signedDistance(const Eigen::Vector3d &p_O) const override;
        Eigen::Vector3d closestSurfacePoint(const Eigen::Vector3d &p_O,
                                            Eigen::Vector3d *normal_O = nullptr) const override;
        Eigen::Vector3d sampleSurface(ompl::RNG &rng, Eigen::Vector3d *normal_O = nullptr) const override;
        std::string describe() const override;

    private:
        double length_;
        double radius_;
        double sideAreaFraction_;  // cylindrical area / total area
    };

    /** \brief Common implementation of the solids of revolution with a straight generatrix: a frustum of
        height h along z, centred, bottom radius rb at z = -h/2 and top radius rt at z = +h/2 (rt = rb: a
        cylinder, rt = 0: a cone with its apex at +h/2).

        Queries are solved exactly as a 2-D problem in the meridian half-plane (r >= 0, z) that contains the
        query point: the profile is the polyline bottom cap (0,-h/2)-(rb,-h/2), side (rb,-h/2)-(rt,h/2) and
        top cap (rt,h/2)-(0,h/2) (absent for a cone); the nearest point of the polyline, rotated back,
        is the nearest surface point (rims and apex included). Query points on the axis use the meridian
        through +x. */
    class FrustumPrimitive : public Primitive
    {
    public:
        /** \brief Height h (m). */
        double height() const
        {
            return height_;
        }
        /** \brief Radius at z = -h/2 (m). */
        double bottomRadius() const
        {
            return bottomRadius_;
        }
        /** \brief Radius at z = +h/2 (m; 0 for a cone). */
        double topRadius() const
        {
            return topRadius_;
        }
        /** \brief Whether the top is an apex (top radius 0). */
        bool hasApex() const
        {
            return topRadius_ == 0.0;
        }
        /** \brief Outward unit normal of the lateral surface in the meridian plane as (radial, axial)
            components: (h, rb - rt) / sqrt(h^2 + (rb - rt)^2). */
        const Eigen::Vector2d &sideNormal2d() const
        {
            return sideNormal_;
        }
        /** \brief Slant length of the lateral surface (m). */
        double slantLength() const
        {
            return slant_;
        }

        double signedDistance(const Eigen::Vector3d &p_O) const override;
        /** \brief The largest signed distance to the profile's three edge lines (bottom, top, side): no closest-point
            search. */
        double distanceLowerBound(const Eigen::Vector3d &p_O) const override;
        Eigen::Vector3d closestSurfacePoint(const Eigen::Vector3d &p_O,
                                            Eigen::Vector3d *normal_O = nullptr) const override;
        Eigen::Vector3d sampleSurface(ompl::RNG &rng, Eigen::Vector3d *normal_O = nullptr) const override;

    protected:
        /** \brief Validate \a spec (of any of the three types) and set up the profile from (h, rb, rt). */
        FrustumPrimitive(ShapeSpec spec, const std::string &context, double height, double bottomRadius,
                         double topRadius);

    private:
        /** \brief Nearest profile point to (r, z); returns the signed distance and writes the 2-D point and
            the 2-D outward normal. */
        double solveProfile(double r, double z, Eigen::Vector2d &q, Eigen::Vector2d &n) const;

        double height_, bottomRadius_, topRadius_;
        double slant_;
        Eigen::Vector2d sideNormal_;
        Eigen::Vector2d rimBottomNormal_;  // mean of bottom-cap and side normals
        Eigen::Vector2d rimTopNormal_;     // mean of side and top-cap normals ((0, 1) at an apex)
        double areaCdf_[2];                // cumulative area fractions: bottom cap, side (top cap: rest)
    };

    /** \brief Cylinder of height h and radius r, axis along z, centred at the origin. */
    class CylinderPrimitive final : public FrustumPrimitive
    {
    public:
        /** \brief Cylinder with \a height and \a radius (m, finite, > 0). */
        CylinderPrimitive(double height, double radius);
        /** \brief Radius (m). */
        double radius() const
        {
            return bottomRadius();
        }
        std::string describe() const override;
    };

    /** \brief Cone of height h and base radius r: base at z = -h/2, apex at z = +h/2. */
    class ConePrimitive final : public FrustumPrimitive
    {
    public:
        /** \brief Cone with \a height and base \a radius (m, finite, > 0). */
        ConePrimitive(double height, double radius);
        /** \brief Base radius (m). */
        double radius() const
        {
            return bottomRadius();
        }
        std::string describe() const override;
    };

    /** \brief Truncated cone (frustum): bottom radius rb at z = -h/2, top radius rt at z = +h/2 (rt may be
        larger than rb; rt = 0 is a cone). */
    class TruncatedConePrimitive final : public FrustumPrimitive
    {
    public:
        /** \brief Frustum with \a height, \a bottomRadius (finite, > 0) and \a topRadius (finite, >= 0) (m). */
        TruncatedConePrimitive(double height, double bottomRadius, double topRadius);
        std::string describe() const override;
    };

    /** \brief The convex hull of a set of points (qhull), a target of its own rather than an approximation: a
        real object's hull when no primitive fits it (ObjectAbstraction), or a polyhedral object given as vertices
        (scene YAML type convex_polyhedron).

        The hull is triangulated; coplanar triangles are merged into faces (planar convex polygons, the faces
        the approach rules use). Queries are exact: inside, the nearest face plane (the projection onto it lies on
        that face); outside, the nearest point over the triangles facing the point. On an edge or a vertex the
        surface normal is the normalised mean of the normals of the faces through the point (as for the other
        primitives). Sampling is area-uniform over the triangles. Every query costs O(triangles) at most and
        allocates nothing. */
    class ConvexPolyhedronPrimitive final : public Primitive
    {
    public:
        /** \brief A maximal planar face of the hull. */
        struct Face
        {
            /** Outward unit normal and offset: n . x + offset = 0 on the face, < 0 inside. */
            Eigen::Vector3d normal;
            double offset{0.0};
            /** The face's corners, counter-clockwise about the normal (m, in O). */
            std::vector<Eigen::Vector3d> polygon;
            /** Area centroid (m) and area (m^2). */
            Eigen::Vector3d centroid;
            double area{0.0};
        };

        /** \brief The hull of \a vertices (in O, m). Throws ompl_grasp::Error (naming the problem: fewer than 4
            or too many points, a non-finite one, points that span no volume) as ShapeSpec::validate. */
        explicit ConvexPolyhedronPrimitive(std::vector<Eigen::Vector3d> vertices);

        /** \brief The hull's vertices (a subset of the input points, m). */
        const std::vector<Eigen::Vector3d> &hullVertices() const
        {
            return hullVertices_;
        }

        /** \brief The hull's triangles (indices into hullVertices(), counter-clockwise seen from outside). */
        const std::vector<Eigen::Vector3i> &triangles() const
        {
            return triangles_;
        }

        /** \brief The faces (coplanar triangles merged), largest first. */
        const std::vector<Face> &faces() const
        {
            return faces_;
        }

        /** \brief The edges of the triangulation (pairs of indices into hullVertices(), each once); they include
            the diagonals inside the faces, which lie on the surface too. */
        const std::vector<std::pair<int, int>> &edges() const
        {
            return edges_;
        }

        /** \brief max over the shape of n . x (n need not be unit). */
        double support(const Eigen::Vector3d &n) const;

        /** \brief Where the ray o + t u (t >= 0, u unit) enters the shape: false if it misses it or \a o is
            inside. \param[out] t distance along u; \param[out] normal_O (optional) normal of the face entered. */
        bool rayEntry(const Eigen::Vector3d &o, const Eigen::Vector3d &u, double &t,
                      Eigen::Vector3d *normal_O = nullptr) const;

        double signedDistance(const Eigen::Vector3d &p_O) const override;
        /** \brief The largest face-plane value: exact inside, a separating-plane bound outside. */
        double distanceLowerBound(const Eigen::Vector3d &p_O) const override;
        Eigen::Vector3d closestSurfacePoint(const Eigen::Vector3d &p_O,
                                            Eigen::Vector3d *normal_O = nullptr) const override;
        Eigen::Vector3d sampleSurface(ompl::RNG &rng, Eigen::Vector3d *normal_O = nullptr) const override;
        /** \brief e.g. "convex_polyhedron of 12 vertices, 8 faces, 0.1 x 0.08 x 0.12" (the extents along O). */
        std::string describe() const override;

    private:
        /* Normal at a surface point q: the mean of the normals of the face planes through it. */
        Eigen::Vector3d surfaceNormal(const Eigen::Vector3d &q, int nearestFace) const;

        std::vector<Eigen::Vector3d> hullVertices_;
        std::vector<Eigen::Vector3i> triangles_;
        std::vector<int> triangleFace_;         ///< face of each triangle
        std::vector<double> cumulativeArea_;    ///< triangle areas, accumulated
        std::vector<Face> faces_;
        std::vector<std::pair<int, int>> edges_;
    };
}  // namespace ompl_grasp

#endif
