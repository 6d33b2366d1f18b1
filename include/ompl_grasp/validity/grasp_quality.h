/* ompl_grasp: grasp-quality math (grasp matrix, force-closure LPs, Ferrari-Canny epsilon, Harada ellipsoid). */
#ifndef OMPL_GRASP_VALIDITY_GRASP_QUALITY_H
#define OMPL_GRASP_VALIDITY_GRASP_QUALITY_H

#include <cstddef>
#include <memory>
#include <vector>

#include <Eigen/Core>

namespace ompl_grasp
{
    /** \brief One contact between a finger and the object.

        All positions (and the \a center arguments below) are expressed in one common frame O, usually
        the object or world frame: \a position is p_OC (m), \a normal is the contact normal in O.

        \par Contact frame (n, t, o)
        Every function here builds the same right-handed orthonormal frame per contact (see
        contactFrame()): n = normal / |normal| (pointing into the object); t = the projection of
        \a tangent onto the plane orthogonal to n, normalised, when \a tangent is non-zero, else the
        deterministic branchless basis of Duff et al., "Building an orthonormal basis, revisited",
        JCGT 6(1), 2017 (for n = (0, 0, 1) it gives t = (1, 0, 0)); o = n x t. The frame only matters
        where friction cones are linearised (LP2 pyramids, epsilon cone edges) and for the column order of
        graspMatrix(); give \a tangent when results must follow a rigid motion exactly.

        \par Input checks (all functions)
        ompl_grasp::Error naming "contacts[i].field" when a position, normal or tangent component or mu is
        NaN/infinite, when |normal| < 1e-6 (treated as zero; any other length is normalised, so normals
        need not be unit), when mu < 0, or when a non-zero tangent is parallel to the normal (its component
        orthogonal to n is shorter than 1e-6 |tangent|). */
    struct Contact
    {
        Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< p_OC, contact point (m)
        Eigen::Vector3d normal = Eigen::Vector3d::Zero();    ///< contact normal, pointing into the object
        double mu = 0.5;                                     ///< Coulomb friction coefficient (>= 0)
        int link = -1;                                       ///< hand link that touches (informational only)
        Eigen::Vector3d tangent = Eigen::Vector3d::Zero();   ///< optional first tangent t; zero = automatic
    };

    /** \brief Contact models of Prattichizzo & Trinkle (Springer Handbook of Robotics, ch. 28). */
    enum class ContactModel
    {
        PointWithFriction,  ///< 3 force components (f_n, f_t, f_o) per contact
        SoftFinger          ///< 3 force components plus the torsional moment m_n about n
    };

    /** \brief Request for checkForceClosure().

        \par Torque scaling
        Object wrenches are (f; tau / L) with tau = (p_OC - c) x f, so every wrench component is in N. L is
        \a torqueScale (m; the object's characteristic length, e.g. the primitive's radius); 0 selects
        L = max_i |p_OC_i - c| (1 m if that is below 1e-9 m).

        \par Soft-finger generators (the seed's S_i) and the LP2 face matrix F_i
        The per-contact LP variables are lambda_i = (f_n, f_t, f_o[, m_n / L]) in N (the torsional moment is
        divided by L, so its generators carry the seed's "b v_i" as b = L, v_i = b_v). The friction cone is
        the cone spanned by the n_g = \a pyramidSides edges s_k = (1, mu cos(2 pi k / n_g), mu sin(2 pi k / n_g)
        [, 0]), k = 0..n_g-1, plus for SoftFinger the 2 torsional generators (1, 0, 0, +b_v) and
        (1, 0, 0, -b_v), b_v = \a torsionalFriction (dimensionless: |m_n| <= b_v L f_n). F_i holds the unit
        inward normals of that cone's faces (rows), so (F_i lambda_i)_j is the Euclidean distance (N) of
        lambda_i from face j: with r = mu cos(pi / n_g) and phi_k = (2k + 1) pi / n_g,
        PointWithFriction: n_g faces (r, -cos phi_k, -sin phi_k) / sqrt(r^2 + 1);
        SoftFinger: 2 n_g faces (r b_v, -b_v cos phi_k, -b_v sin phi_k, -+r) / sqrt(r^2 b_v^2 + b_v^2 + r^2).
        With mu = 0 the cone has an empty interior, so LP2 gives d* = 0 (the seed's Int(F) condition):
        frictionless form closure is not reported. */
    struct ForceClosureOptions
    {
        ContactModel model = ContactModel::SoftFinger;  ///< contact model for G, LP2 and LP3
        int pyramidSides = 8;                           ///< n_g, sides of the friction pyramid (>= 3)
        double torsionalFriction = 0.1;  ///< b_v (dimensionless, see above); > 0 for SoftFinger, >= 0 otherwise
        Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< c = p_OCm, torque reference point (m)
        /** \brief (optional) hand Jacobian J (m x n_q), rows in graspMatrix() column order (per contact
            v_n, v_t, v_o[, omega_n] in the contact frame; m = 3 or 4 times the contact count); LP3 runs only
            when it is given. Only J^T lambda = 0 is used, so any joint-velocity units work. */
        const Eigen::MatrixXd *handJacobian = nullptr;
        double torqueScale = 0.0;       ///< L (m); 0 = automatic (see above); must be >= 0
        double rankTolerance = 1e-9;    ///< singular values <= rankTolerance * sigma_max(G) count as zero
        double marginTolerance = 1e-9;  ///< LP optima d* <= marginTolerance (N) count as d* = 0
        int lpIterationLimit = 10000;   ///< simplex iteration cap per LP; reaching it throws ompl_grasp::Error
    };

    /** \brief Result of checkForceClosure(); fields after a failed step (the seed's "Break") are 0/false. */
    struct ForceClosureResult
    {
        int rankG = 0;  ///< rank of the 6 x m grasp matrix G (SVD, options.rankTolerance)
        /** \brief LP2 optimum d* (N): the largest d such that an equilibrating contact force set
            (G lambda = 0) exists with every lambda_i at distance >= d from every face of its linearised cone,
            under the normalisation sum_i f_n,i <= n_c (mean normal force <= 1 N). 0 if rankG < 6. */
        double formClosureMargin = 0.0;
        /** \brief LP3 optimum d* (N): the largest d such that some lambda in N(G) with J^T lambda = 0 has all
            normal components f_n,i >= d (sum_i f_n,i <= n_c; no cone constraint, as in the seed). d* > 0
            means N(G) and N(J^T) share a compressive internal force the joints cannot control. 0 when LP3
            did not run (no hand Jacobian, or frictional form closure failed). */
        double internalForceMargin = 0.0;
        bool frictionalFormClosure = false;  ///< rankG == 6 and formClosureMargin > marginTolerance
        /** \brief With a hand Jacobian: frictionalFormClosure and internalForceMargin <= marginTolerance
            (the seed's step 3: LP3 d > 0 means no force closure, d = 0 means force closure). Without one:
            equal to frictionalFormClosure. */
        bool forceClosure = false;
    };

    /** \brief Scratch memory for the functions below (per thread; not thread-safe itself).

        The overloads without a workspace use one thread_local instance. After a warm-up call with the
        largest problem size, epsilonQuality(), haradaQuality() and checkForceClosure() allocate nothing
        (checkForceClosure()'s rare Clp fallback and checkForceClosureClp() allocate inside Clp). */
    class GraspQualityWorkspace
    {
    public:
        GraspQualityWorkspace();
        ~GraspQualityWorkspace();
        GraspQualityWorkspace(const GraspQualityWorkspace &) = delete;
        GraspQualityWorkspace &operator=(const GraspQualityWorkspace &) = delete;

        /** \brief How often the fast epsilon path handed a problem to the qhull path (numerical trouble in
            its hull update or more than 65535 cone edges); 0 in all of this project's tests. */
        std::size_t epsilonFallbackCount() const;
        /** \brief How many LPs (LP2 and LP3 count separately) checkForceClosure() handed from its fast simplex
            to Clp because of numerical trouble; 0 in all of this project's tests. */
        std::size_t forceClosureFallbackCount() const;
        /** \brief How many LPs the fast simplex of checkForceClosure() solved itself. */
        std::size_t forceClosureFastSolveCount() const;

        struct Impl;
        /** \brief Internal state (for the implementation files). */
        Impl &impl()
        {
            return *impl_;
        }

    private:
        std::unique_ptr<Impl> impl_;
    };

    /** \brief Contact frame of \a contact as the columns [n t o] of a rotation matrix R_OF (see Contact).
        Throws ompl_grasp::Error (field names "contact.") for invalid input. */
    Eigen::Matrix3d contactFrame(const Contact &contact);

    /** \brief Grasp matrix G (6 x 3 n_c for PointWithFriction, 6 x 4 n_c for SoftFinger) mapping the stacked
        contact forces lambda (per contact f_n, f_t, f_o [N][, m_n N m] in the frame (n, t, o)) to the
        object wrench (f; tau / L) about \a center c (p_OCm, m): columns (d; (p - c) x d / L) for d = n, t, o
        and, for SoftFinger, (0; n / L). This overload uses L = 1 m (physical wrench (f; tau)). */
    Eigen::MatrixXd graspMatrix(const std::vector<Contact> &contacts, const Eigen::Vector3d &center,
                                ContactModel model);

    /** \brief graspMatrix() with torques divided by \a torqueScale L (m, finite, > 0). */
    Eigen::MatrixXd graspMatrix(const std::vector<Contact> &contacts, const Eigen::Vector3d &center,
                                ContactModel model, double torqueScale);

    /** \brief The seed's three-step force-closure test (Prattichizzo & Trinkle's LP2/LP3).

        The LPs are solved by an exact dense simplex sized for grasps (validity/grasp_quality_simplex.cpp, a few
        microseconds, no allocation after warm-up); when it meets numerical trouble it hands the LP to COIN-OR
        Clp (counted by GraspQualityWorkspace::forceClosureFallbackCount()). checkForceClosureClp() solves every
        LP with Clp (the reference; agreement is tested on random contact sets).

        1. rank(G) (SVD of G in LP variables, relative tolerance options.rankTolerance); rank < 6: stop.
        2. LP2: maximise d s.t. G lambda = 0, F lambda - 1 d >= 0, d >= 0, e lambda <= n_c (e sums the normal
           components); d* > marginTolerance means frictional form closure, else stop.
        3. Only with options.handJacobian: LP3: maximise d s.t. G lambda = 0, J^T lambda = 0,
           E lambda - 1 d >= 0 (E lambda = the normal components), d >= 0, e lambda <= n_c; d* >
           marginTolerance means force closure does NOT exist, d* = 0 that it does.
        Fewer than 2 contacts (including none) give rankG < 6 and no closure; never throws for geometry.
        \throws ompl_grasp::Error for bad input (see Contact; pyramidSides < 3; torsionalFriction NaN, < 0,
        or 0 with SoftFinger; torqueScale NaN or < 0; non-finite center; tolerances NaN or < 0;
        lpIterationLimit < 0; handJacobian with the wrong row count or non-finite entries) and when neither
        solver reaches an optimum (the message carries every contact, mu and option at 17 digits). */
    ForceClosureResult checkForceClosure(const std::vector<Contact> &contacts,
                                         const ForceClosureOptions &options = {});

    /** \brief checkForceClosure() with explicit scratch memory. */
    ForceClosureResult checkForceClosure(const std::vector<Contact> &contacts, const ForceClosureOptions &options,
                                         GraspQualityWorkspace &workspace);

    /** \brief Reference path of checkForceClosure(): the same three steps with every LP solved by COIN-OR Clp
        (primal simplex, Dantzig pricing, no scaling). Same results (d* to about 1e-9 relative), same exceptions;
        about 20-40x slower, and Clp allocates inside every solve. */
    ForceClosureResult checkForceClosureClp(const std::vector<Contact> &contacts,
                                            const ForceClosureOptions &options = {});

    /** \brief checkForceClosureClp() with explicit scratch memory. */
    ForceClosureResult checkForceClosureClp(const std::vector<Contact> &contacts, const ForceClosureOptions &options,
                                            GraspQualityWorkspace &workspace);

    /** \brief Ferrari-Canny L1 epsilon quality with GraspIt's conventions (fast exact path).

        Each contact i gives K = \a coneEdges unit-normal cone edges f_ik = n + mu (cos(2 pi k / K) t +
        sin(2 pi k / K) o) (not normalised, |f_ik| = sqrt(1 + mu^2) N) and the wrenches
        w_ik = (f_ik; (p_i - c) x f_ik / L), L = \a torqueScale (m), c = \a center (p_OCm, m). The result is
        the radius of the largest origin-centred ball inside conv{w_ik}, i.e. the distance from the origin
        to the nearest hull facet (N in the scaled wrench space). It is exactly 0 when the origin is not
        strictly inside the hull (no force closure, or within 1e-9 max|w| of the boundary) and for
        degenerate sets: fewer than 2 contacts, or wrenches spanning fewer than 6 affine dimensions (within
        1e-9 max|w|, e.g. any 2 contacts). Never negative, never throws for geometry.

        Method: an expanding-polytope search (EPA-style lazy incremental hull): start from a maximal
        simplex of wrenches, repeatedly take the facet whose plane is closest to (or most beyond) the origin
        and add the wrench of largest support h(u) = max_ik u . w_ik along its normal; stop when no wrench
        lies more than 1e-10 max|w| beyond that facet (then epsilon is within that bound of the true value)
        or when h(u) <= 0 proves the origin lies outside. Only the hull near the origin is built.
        Numerical trouble (or more than 65535 wrenches) hands the problem to epsilonQualityQhull().
        \throws ompl_grasp::Error for bad input (see Contact; torqueScale not finite or <= 0; coneEdges < 3;
        non-finite center). */
    double epsilonQuality(const std::vector<Contact> &contacts, const Eigen::Vector3d &center,
                          double torqueScale, int coneEdges = 8);

    /** \brief epsilonQuality() with explicit scratch memory (allocates nothing after warm-up). */
    double epsilonQuality(const std::vector<Contact> &contacts, const Eigen::Vector3d &center, double torqueScale,
                          int coneEdges, GraspQualityWorkspace &workspace);

    /** \brief Reference path for epsilonQuality(): the same quantity from the full qhull (libqhull_r,
        options "qhull", retried with "qhull QJ") hull: min over facets of the origin's distance to the facet
        plane, with the same degenerate-set and zero rules. Slow (milliseconds for 4 x 8 wrenches).
        \throws ompl_grasp::Error for the same bad input as epsilonQuality() and if qhull fails twice. */
    double epsilonQualityQhull(const std::vector<Contact> &contacts, const Eigen::Vector3d &center,
                               double torqueScale, int coneEdges = 8);

    /** \brief Harada et al. (ICRA 2008) ellipsoidal grasp quality, f_max = 1 N.

        Each point contact's force set is approximated by the ellipsoid centred at f_max n with semi-axis
        f_max / sqrt(2) along n and mu f_max / sqrt(2) along t and o: (f_i - n_i)^T S_i (f_i - n_i) <= 1,
        S_i^-1 = ((1 - mu^2) n n^T + mu^2 I) / 2. Summing the n_c constraints gives the single quadratic
        constraint sum_i (f_i - n_i)^T S_i (f_i - n_i) <= n_c (a relaxation of the product of the per-contact
        ellipsoids), whose image under G (PointWithFriction, torques divided by L = \a torqueScale, m, about
        c = \a center) is the wrench ellipsoid {w_c + M^1/2 z : |z| <= 1}, w_c = sum_i (n_i; (p_i - c) x n_i / L),
        M = n_c G S^-1 G^T. The result is the radius (N in the scaled wrench space) of the largest
        origin-centred 6-D ball inside that ellipsoid: the distance from the origin to the ellipsoid surface,
        from the eigen-decomposition of M and a monotone scalar (secular) equation solved by bisection.
        0 if the ellipsoid is degenerate (rank M < 6, relative 1e-12, e.g. fewer than 3 contacts) or does not
        contain the origin strictly. Invariant under rigid motions of contacts + center.
        \throws ompl_grasp::Error for bad input (see Contact; torqueScale not finite or <= 0; non-finite
        center). */
    double haradaQuality(const std::vector<Contact> &contacts, const Eigen::Vector3d &center, double torqueScale);

    /** \brief haradaQuality() with explicit scratch memory (allocates nothing after warm-up). */
    double haradaQuality(const std::vector<Contact> &contacts, const Eigen::Vector3d &center, double torqueScale,
                         GraspQualityWorkspace &workspace);

    /** \brief Request for squeezeBalance(): the object's load and the hand's squeeze.

        Task-wrench test with bounded normal forces (the task wrench space idea of Li and Sastry, IEEE J. Robotics
        and Automation 4(1), 1988, and Borst, Fischer and Hirzinger, ICRA 2004, with the normal-force bounds of
        Kirkpatrick, Mishra and Yap, 1992), for a hand whose fingers squeeze rather than apply arbitrary forces:
        every finger contact presses with a normal force in [fingerForce, forceRatio fingerForce] (the BarrettHand's
        three motors close with equal torque, so no finger contact can be left unloaded), passive contacts (the palm)
        with any normal force >= 0; tangential forces lie in the friction pyramid |f_t| + |f_o| <= mu' f_n with
        mu' = mu / frictionSafetyFactor (inscribed in Coulomb's cone). The set must hold the object's weight scaled
        by (g + a) / g and by (g - a) / g (a = the acceleration of the lift and shake) with zero net force and zero
        net torque about the centre of mass. Forces in N, lengths in m; the contacts and centre are in the world
        frame (or any frame in which \a up is given). */
    struct SqueezeBalanceOptions
    {
        double objectMass = 0.3;            ///< kg (> 0)
        double gravity = 9.81;              ///< m/s^2 (> 0)
        double acceleration = 2.0;          ///< m/s^2, largest vertical acceleration of the transport, in [0, gravity)
        Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  ///< direction opposite to gravity (non-zero; normalised)
        Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< centre of mass (m)
        /** \brief N (> 0), least normal force of every active (finger) contact. Default 5 N: a third of the BH8-280's
            ~15 N fingertip force, so the 0.3 kg load (3.5 N with the shake) is not negligible against the squeeze. */
        double fingerForce = 5.0;
        double forceRatio = 2.0;            ///< >= 1: active normal forces lie in [fingerForce, forceRatio fingerForce]
        double frictionSafetyFactor = 1.0;  ///< >= 1: every contact's mu is divided by it
    };

    /** \brief True when the squeeze of the contacts (active[i] != 0: a finger contact with a bounded normal force;
        0: passive, e.g. the palm) can hold the load of \a options (see SqueezeBalanceOptions): two feasibility LPs,
        one per load. Up to 4 contacts the equilibrium rows are eliminated (SVD) and the phase-1 LP of the friction
        and force-bound rows is solved by the certified dense simplex of the force-closure fast path (no allocation
        after warm-up, ~40x faster than Clp); its result is used when it is clear by 1e-7 N (held) or 1e-6 N
        (dropped), otherwise, and for more contacts, COIN-OR Clp decides (squeezeBalanceClp()). \a active must have
        one entry per contact. Throws Error naming the field for invalid contacts (see Contact) or options, or a
        size mismatch; returns false without contacts. */
    bool squeezeBalance(const std::vector<Contact> &contacts, const std::vector<char> &active,
                        const SqueezeBalanceOptions &options);

    /** \brief squeezeBalance() always solved with COIN-OR Clp (the reference path; allocates per call). */
    bool squeezeBalanceClp(const std::vector<Contact> &contacts, const std::vector<char> &active,
                           const SqueezeBalanceOptions &options);
}  // namespace ompl_grasp

#endif
