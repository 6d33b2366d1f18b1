/* ompl_grasp: Miller-style approach directions and preshapes per primitive shape. */
#ifndef OMPL_GRASP_GOALS_APPROACH_RULES_H
#define OMPL_GRASP_GOALS_APPROACH_RULES_H

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/goals/Primitive.h"
#include "ompl_grasp/validity/HandGeometry.h"

namespace ompl_grasp
{
    /** \brief BarrettHand preshapes as spread angles (rad, the spread joint of F1/F2, range 0..pi). */
    namespace spread
    {
        /** \brief "Two opposing one": F1 and F2 side by side (-x of G) opposing F3 (+x of G). */
        constexpr double twoOpposingOne = 0.0;
        /** \brief "Circle": three fingers about 120 deg apart (F1/F2 spread 60 deg each). */
        constexpr double circle = 1.0471975511965976;
        /** \brief "T": F1 and F2 opposing each other across the palm, F3 perpendicular. */
        constexpr double tee = 1.5707963267948966;
    }  // namespace spread

    /** \brief Settings of ApproachRules (the request). Defaults follow Miller et al. 2003 where the paper gives
        a value (a stand-off of about 80 mm) and are otherwise chosen for the BH8-280 and table-top objects; the
        stand-off and the apertures follow the hand's geometry (\a hand).

        Sampling jitter, applied by ApproachRules::sample() in this order to the nominal frame of a rule:
        1. surface offset: the target point slides over the rule's patch. Along G y (the direction in which
           the fingers do not close) it ranges over the whole patch shrunk by \a edgeMargin (sides of solids of
           revolution: the whole admissible height and every azimuth; box faces: the whole face extent along
           G y); across (along G x) and on caps it moves at most \a maxSurfaceOffset from the nominal point
           (the ellipsoid's principal-axis rule: at most maxSurfaceOffset along G x and G y, projected back
           onto the surface); the sphere, capsule-end and ellipsoid-normal rules draw the direction or the
           surface point (area-uniform) at random instead, and the apex rule keeps the apex;
        2. tilt: the approach axis G z is tilted away from the surface normal by an angle in [0, maxTilt]
           (uniform over the spherical cap), about a uniformly drawn axis perpendicular to z;
        3. roll about the tilted G z: uniform in [-pi, pi) for circle-preshape rules (sphere, caps, apex,
           capsule ends), otherwise uniform in [-maxRoll, maxRoll] (two-opposing-one rules also pick the
           180 deg flipped hand, which swaps the sides of F3 and F1/F2, with probability 1/2).
        For the two-opposing-one (spread 0) rules the open fingers straddle the object: the jitters that move them
        across it share the gap that each finger has beyond \a fingerClearance ((hand.aperture - width) / 2 -
        fingerClearance, the width being the object's extent across G x at the target) in equal parts: the offset
        across, the tilt and the roll on box faces and the ellipsoid's axes; the tilt and the roll on the sides of
        solids of revolution and the ellipsoid's normals; the offset and the tilt on a cap pinch (any roll); the
        tilt alone for the ball. So the open fingers pass the object on both sides however close its width is to
        hand.aperture - 2 fingerClearance. A wider object that leaves at least 1 mm per side (the IK tolerance) gets
        none of these (it is approached along the rule's nominal frame); a still wider one keeps the full jitter: the
        first finger that touches it ends the slide, the fingertips near its widest section.
        The origin of G is then placed \a standoff metres before the target point along the tilted G z. */
    struct ApproachOptions
    {
        /** \brief The open hand. Unset: HandGeometry's defaults (the bundled BH8-280 model); GraspGoalRegion
            measures the robot's hand (BarrettHand::openGeometry()) when it is unset. */
        std::optional<HandGeometry> hand;

        /** \brief Distance (m) from the grasp centre point to the surface along the approach axis at the candidate
            pose (Miller: approach starts ~80 mm outside the surface). < 0 (default): from the hand, the open
            fingertips \a standoffClearance before the surface (hand.fingertipReach + standoffClearance: 0.08 m for
            the BH8-280); >= 0: that distance. */
        double standoff = -1.0;

        /** \brief Gap (m, >= 0) between the open fingertips and the surface at the derived stand-off. */
        double standoffClearance = 0.005;

        /** \brief Largest object width (m) the open hand can close around: a rule whose grasp width (the object's
            extent across the closing direction) exceeds it produces no candidates. 0 (default): from the hand,
            hand.aperture for the two-opposing-one rules (the open fingers must pass the object on both sides) and
            hand.circleAperture for the circle-preshape rules; > 0: that width for every rule. */
        double maxAperture = 0.0;

        /** \brief Gap (m, >= 0) between the object and each open spread-0 finger that the sampling jitter never
            uses (see the class comment): the surface offset across, the tilt and the roll of a candidate shrink as
            the object's width approaches hand.aperture - 2 fingerClearance. Default 3 mm: the grasp pose is reached
            within the IK tolerance (1 mm) and the straight approach is interpolated in joint space, both of which
            move the fingers off the sampled line. */
        double fingerClearance = 0.003;

        /** \brief Size of the deterministic direction set used by the sphere, the capsule ends and the
            ellipsoid surface-normal rule: 6 (faces of a cube), 14 (faces and corners) or 26 (faces, edges and
            corners of the 3x3x3 lattice). */
        int directionCount = 26;

        /** \brief Azimuths (>= 1) of the base side approaches of solids of revolution (cylinder, cone,
            frustum, capsule), evenly spaced starting at +x. */
        int sideAzimuths = 8;

        /** \brief Heights (>= 1) of the base side approaches along the generatrix, evenly spread over the
            admissible part of the side (cell centres). */
        int sideLevels = 3;

        /** \brief Minimum distance (m, >= 0) of a target point from an edge (rim) of the face it lies on,
            where the geometry allows it (a face smaller than twice the margin uses its centre line). */
        double edgeMargin = 0.01;

        /** \brief Largest offset (m, >= 0) of a sampled target point from the nominal point across the
            closing direction and on caps. */
        double maxSurfaceOffset = 0.01;

        /** \brief Largest tilt (rad, in [0, pi/2)) of the sampled approach axis from the surface normal. */
        double maxTilt = 0.17453292519943295;  // 10 deg

        /** \brief Largest roll jitter (rad, in [0, pi]) about the approach axis for rules with a preferred
            roll. */
        double maxRoll = 0.2617993877991494;  // 15 deg

        /** \brief Largest angle (rad, >= 0) by which the tilt and the roll together may turn the closing direction
            G x of a rule with a preferred roll (the tilt about G x, which leaves G x in place, keeps maxTilt).
            Infinity (default): maxTilt and maxRoll only. A parallel jaw's flat pads, turned against a face or a
            side, touch it at one edge each, diagonally across the object, and the pair loses force closure:
            GraspGoalRegion sets 0 for those hands when this is left infinite. */
        double maxClosingTurn = std::numeric_limits<double>::infinity();

        /** \brief Optional sampling weights (>= 0, finite, not all zero over the feasible rules), one per rule
            of the primitive's rule table (see ApproachRules); empty = the defaults listed there. Weights only
            affect sample(); candidates() always lists every feasible rule. */
        std::vector<double> ruleWeights;

        /** \brief Factor (>= 0, finite) on the default weights of the circle-preshape rules (sphere_directions,
            caps, cone apex, capsule ends) while a two-opposing-one rule of the same primitive is feasible; they
            keep their listed weight when no other rule is feasible, and ruleWeights, when given, is used as is.
            Default 1: Miller's weights (with the MuJoCo check's synchronised close the circle-preshape grasps hold
            as often as the others; docs/BENCHMARKS.md "Synchronised close"); 0 samples them only where nothing else
            fits. */
        double circlePreshapeWeight = 1.0;

        /** \brief Default weight (>= 0, finite) of the cylinder's cap-pinch rules (cylinder_bottom_cap_pinch,
            cylinder_top_cap_pinch): the caps approached with the two-opposing-one preshape, F1/F2 and F3 closing
            on the side next to the cap. They give a standing can a top grasp without the circle preshape (a can
            in an open box or among boxes on a table: 1.1-3.7 ms to the first grasp instead of 10-17 ms behind
            the circle fallback), and held 11 of 11 in MuJoCo (bench/physics_rate). Low by default (0.2 against
            2 for the side) so that side grasps stay the usual choice where they are free. 0 disables them. */
        double capPinchWeight = 0.2;

        /** \brief Factor (>= 0, finite) on the weight of the rules onto the narrow end of a tapered solid (the
            apex rules cone_apex and truncated_cone_apex, and a truncated cone's cap on its narrower end), on top
            of circlePreshapeWeight, while a two-opposing-one rule of the same primitive is feasible; so it also
            holds in GraspGoalRegion's circle fallback (circlePreshapeWeight 1). Default 0: the fingers of the
            circle preshape close on the side widening away from the palm and push the object out of the hand;
            in MuJoCo the tip grasps never lifted the cone (bench/physics_rate: 0 of 13) and the narrow-cap
            grasps of truncated cones held 0 of 26 (bench/size_sweep). Where such a rule is the only feasible
            one it keeps its weight; ruleWeights, when given, is used as is. */
        double apexWeight = 0.0;

        /** \brief Throws ompl_grasp::Error naming the field if a value is out of range (hand: HandGeometry::validate(),
            prefixed "ApproachOptions.hand: "). */
        void validate() const;

        /** \brief A copy with \a hand set (HandGeometry's defaults when unset) and \a standoff resolved (>= 0, see
            standoff); validates first. */
        ApproachOptions resolved() const;
    };

    /** \brief One approach: where the hand's grasp frame G starts, and with which preshape. */
    struct ApproachCandidate
    {
        /** \brief Pose of the grasp frame G in the object frame O at the stand-off position: +z of G points
            along the approach direction toward the object, and the ray from the origin along +z first meets the
            surface after exactly \a standoff metres; the fingers close in the G x-z plane (F3 on +x). */
        Eigen::Isometry3d X_OG{Eigen::Isometry3d::Identity()};
        /** \brief Preshape spread (rad, 0..pi; see ompl_grasp::spread). */
        double spread{0.0};
        /** \brief Stand-off distance along G z (m). */
        double standoff{0.0};
        /** \brief Index of the producing rule in ApproachRules::rules(), -1 if none. */
        int rule{-1};
        /** \brief Extent (m) of the object across G x that the open spread-0 fingers straddle at the nominal pose of
            the rule (before the jitter); 0 for the circle-preshape rules. */
        double width{0.0};
    };

    /** \brief Description of one rule of a primitive (for statistics and configuration). */
    struct ApproachRuleInfo
    {
        /** \brief Rule name, e.g. "cylinder_side". */
        std::string name;
        /** \brief Sampling weight in effect (default or from ApproachOptions::ruleWeights). */
        double weight{0.0};
        /** \brief Preshape spread used by the rule (rad). */
        double spread{0.0};
        /** \brief Whether the roll about the approach axis is free (circle preshape rules). */
        bool anyRoll{false};
        /** \brief Whether the object fits the hand for this rule (a rule that is not feasible has no
            candidates and is never sampled). */
        bool feasible{false};
        /** \brief Number of base candidates of the rule in candidates(). */
        std::size_t candidateCount{0};
    };

    namespace detail
    {
        class ApproachRule;
    }

    /** \brief Approach directions and preshapes for one primitive, after Miller, Knoop, Christensen & Allen,
        "Automatic grasp planning using shape primitives", ICRA 2003.

        All frames are in the primitive's frame O (see ApproachCandidate for G). The fingers close in the G x-z
        plane, so a two-opposing-one grasp (spread 0) squeezes the object along G x; "width" below is the
        object's extent that the hand must close around, and rules whose width exceeds the aperture
        (ApproachOptions::maxAperture; by default the hand's HandGeometry::aperture for spread-0 rules and
        HandGeometry::circleAperture for circle-preshape rules) are not feasible, nor are circle-preshape rules
        narrower than HandGeometry::circleMinWidth. Default weights are given in brackets (circle-preshape
        rules: times ApproachOptions::circlePreshapeWeight, 1 by default, while a spread-0 rule is feasible).

        Rule tables (the index is the rule index of ApproachCandidate::rule):
        - sphere: 0 "sphere_directions" [1]: through the centre along each direction of the direction set
          (sample(): uniform direction), circle preshape, any roll; width = diameter.
          1 "sphere_two_opposing_one" [1]: the same directions with the two-opposing-one preshape (spread 0), G y
          (the F1/F2 pair) along the projection of O z (G x along the least aligned axis within 11.5 deg of +-z),
          both signs: from the side the fingers close in O's x-y plane around a ball resting on a support below
          it. F3 and F1/F2 close from equal distances (the circle preshape's knuckles are not
          equidistant from the palm axis, and the hand cannot be centred on them while the spread-0 planning hand
          must stay clear of the object; see GraspGoalOptions::centreCirclePreshape).
        - ellipsoid: 0 "ellipsoid_principal_axes" [1]: along +-x, +-y, +-z onto the axis end points, G x along
          the shorter of the two other axes (both signs), spread 0; width = twice that semi-axis.
          1 "ellipsoid_surface_normals" [1]: against the outward normal at the points whose normals are the
          non-axis directions of the direction set (sample(): area-uniform surface points), G x along the
          tangent projection of the shorter of the two axes least aligned with the normal, spread 0.
        - box: 0 "box_face_short_side" [1]: along each of the 6 face normals onto the face centre, G x along
          the shorter side of the face (both signs), spread 0; width = shorter side.
          1 "box_face_long_side" [0.25]: the same hand rolled by 90 deg (G x along the longer side) when the
          longer side fits (width = longer side); on a square face the two rules use the two face axes.
        - cylinder: 0 "cylinder_side" [2]: perpendicular to the axis toward it at sideAzimuths x sideLevels
          points of the side, G y parallel to the axis (both signs), spread 0; width = diameter.
          1 "cylinder_bottom_cap", 2 "cylinder_top_cap" [0.5 each]: along +z / -z onto the cap centres,
          circle preshape, base rolls 0, 90, 180, 270 deg, any roll; width = diameter.
          3 "cylinder_bottom_cap_pinch", 4 "cylinder_top_cap_pinch" [ApproachOptions::capPinchWeight, 0.2]: the
          same approaches with the two-opposing-one preshape (spread 0), any roll.
        - cone: 0 "cone_side" [2]: against the normal of the slanted surface (tilted toward the base), toward
          the axis, G y along the generatrix toward the apex (both signs), spread 0; width = the widest diameter
          within the fingers' band along the generatrix (HandGeometry::pairHalfWidth either side of the target) /
          cos^2 of the half-angle, where the tilted fingers cross the axis (levels restricted to where it fits).
          1 "cone_base" [0.5]: along +z onto the base centre, circle
          preshape; width = base diameter. 2 "cone_apex" [0.5]: along -z onto the apex, circle preshape, any
          roll; always feasible (the fingers close around the narrow tip).
        - truncated cone: 0 "truncated_cone_side" [2] as the cone side; 1 "truncated_cone_bottom_cap",
          2 "truncated_cone_top_cap" [0.5 each] as the cylinder caps (width = that cap's diameter); with a top
          radius of 0 rule 2 is "truncated_cone_apex" as for the cone.
        - capsule: 0 "capsule_side" [2] as the cylinder side over the cylindrical part (no edge margin: the
          side blends into the ends); 1 "capsule_ends" [1]: through the centre of either hemisphere along the
          direction-set directions pointing out of that end (z > 0 top, z < 0 bottom), circle preshape, any
          roll (sample(): uniform direction); width = diameter.
        - convex polyhedron (its faces: coplanar hull triangles merged, those of at least 1 cm^2 and 1 % of the
          surface): 0 "polyhedron_face" [1]: along each face's normal onto the centre of mass's projection on it
          (the face's centroid when that is off the face: a grip far from the centre of mass lets the object
          turn in the hand), G x along the direction
          in the face (its principal axes, its edges' normals, opposite face pairs' normals) that needs the
          narrowest grip, both signs, spread 0; width = the object's extent across G x about the approach line
          over the fingers' length (exact for a polyhedron: its vertices and edge crossings), sample(): the target
          moves across as on a box face and at most maxSurfaceOffset along G y. 1 "polyhedron_face_long_side"
          [0.25]: the same hand rolled by 90 deg where that is a different grip that fits.
          2 "polyhedron_opposite_faces" [0.25]: side grasps across two opposite faces (normals within 10 deg of
          anti-parallel, the line along their normal through the centre of mass, else through their centroids'
          midpoint, crossing both): G x along their normal, approaching perpendicular to it from sideAzimuths
          directions onto where the ray toward that point enters the object (an edge or a face; sample(): any
          azimuth, the aim slid at most maxSurfaceOffset along the faces). 3 "polyhedron_directions" [0.25]: onto where
          the ray toward the centre of mass enters, along each direction of the direction set (sample(): a uniform
          direction), G x at the narrowest of 4 rolls 45 deg apart, spread 0: for hulls of rounded parts without
          big faces, and edges and corners. 4 "polyhedron_round_face" [0.5]: onto faces with 6 or more corners
          whose inscribed / circumscribed radius is >= 0.85 (a hexagonal cap), circle preshape, any roll; width =
          the circumscribed diameter.

        Every candidate except the polyhedron's opposite-face and direction rules approaches along the surface
        normal of its target point (so the signed distance of the origin of X_OG equals the stand-off; for those
        two the ray from it meets the surface after the stand-off); sample() adds the jitter documented in ApproachOptions, after
        which the ray from the origin still meets the surface at the stand-off distance (the tilt is below
        90 deg from the normal of a convex shape). The object is immutable and sample() is const and
        allocation-free: safe from several threads, each with its own ompl::RNG. */
    class ApproachRules
    {
    public:
        /** \brief Build the rules and base candidates for \a primitive. Throws ompl_grasp::Error if
            \a primitive is null, or an option is invalid (ApproachOptions::validate, or ruleWeights of the
            wrong size). options() are \a options resolved (ApproachOptions::resolved()). */
        explicit ApproachRules(PrimitivePtr primitive, ApproachOptions options = {});

        /** \brief The primitive the rules are for. */
        const PrimitivePtr &primitive() const
        {
            return primitive_;
        }

        /** \brief The options in effect (resolved: the hand set, the stand-off >= 0). */
        const ApproachOptions &options() const
        {
            return options_;
        }

        /** \brief The rule table of the primitive, in priority order (see the class comment). */
        const std::vector<ApproachRuleInfo> &rules() const
        {
            return infos_;
        }

        /** \brief The deterministic base set: the candidates of every feasible rule, grouped by rule in rule
            order. Empty if the object does not fit the hand for any rule. */
        const std::vector<ApproachCandidate> &candidates() const
        {
            return candidates_;
        }

        /** \brief Whether no rule is feasible (then sample() returns rule == -1). */
        bool empty() const
        {
            return totalWeight_ <= 0.0;
        }

        /** \brief A random approach: pick a feasible rule with probability proportional to its weight, draw its
            continuous parameters and apply the jitter of ApproachOptions. Uses only \a rng (same state, same
            result). If no rule is feasible the result has rule == -1, X_OG = identity and spread 0. */
        ApproachCandidate sample(ompl::RNG &rng) const;

    private:
        PrimitivePtr primitive_;
        ApproachOptions options_;
        std::vector<std::shared_ptr<const detail::ApproachRule>> rules_;
        std::vector<ApproachRuleInfo> infos_;
        std::vector<ApproachCandidate> candidates_;
        std::vector<double> cumulativeWeights_;
        double totalWeight_{0.0};
    };
}  // namespace ompl_grasp

#endif
