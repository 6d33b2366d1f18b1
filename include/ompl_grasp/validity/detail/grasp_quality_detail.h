/* ompl_grasp: internals shared by the grasp-quality implementation files (not public API). */
#ifndef OMPL_GRASP_VALIDITY_DETAIL_GRASP_QUALITY_DETAIL_H
#define OMPL_GRASP_VALIDITY_DETAIL_GRASP_QUALITY_DETAIL_H

#include <cstddef>
#include <cstdint>
#include <memory>
#include <ostream>
#include <vector>

#include <Eigen/Core>

#include "ompl_grasp/validity/grasp_quality.h"

class ClpSimplex;

namespace ompl_grasp
{
    namespace detail
    {
        using Vector6d = Eigen::Matrix<double, 6, 1>;

        /** \brief A validated contact: p (m), orthonormal right-handed frame (n, t, o), mu. */
        struct ContactFrameData
        {
            Eigen::Vector3d p;
            Eigen::Vector3d n;
            Eigen::Vector3d t;
            Eigen::Vector3d o;
            double mu;
        };

        /** \brief Validate \a contacts (messages start with \a function) and write their frames to \a out
            (resized; no allocation once its capacity suffices). */
        void prepareContacts(const std::vector<Contact> &contacts, const char *function,
                             std::vector<ContactFrameData> &out);

        /** \brief Throw unless every component of \a center is finite. */
        void checkCenter(const Eigen::Vector3d &center, const char *function, const char *field);

        /** \brief Throw unless \a torqueScale is finite and > 0. */
        void checkTorqueScale(double torqueScale, const char *function);

        /** \brief Throw unless coneEdges >= 3. */
        void checkConeEdges(int coneEdges, const char *function);

        /** \brief GraspIt cone-edge wrenches (f_ik; (p_i - c) x f_ik / L), contact-major, into \a out. */
        void buildEdgeWrenches(const std::vector<ContactFrameData> &frames, const Eigen::Vector3d &center,
                               double torqueScale, int coneEdges, std::vector<Vector6d> &out);

        /** \brief G in LP variables (per contact f_n, f_t, f_o[, m_n / L]; torsion column (0; n)), 6 x m
            column-major into \a out (6 m doubles). */
        void writeGraspMatrixLp(const std::vector<ContactFrameData> &frames, const Eigen::Vector3d &center,
                                double torqueScale, bool soft, double *out);

        /** \brief max_i |w_i| (0 for an empty set). */
        double maxNorm(const std::vector<Vector6d> &w);

        /** \brief Greedy maximal simplex: picks 7 affinely independent points of \a w into \a simplex, each
            at distance > \a tolerance from the affine hull of the earlier ones. Returns false (degenerate
            set, affine dimension < 6) if that is impossible. \a scratch holds residuals (no allocation once
            its capacity suffices). */
        bool selectInitialSimplex(const std::vector<Vector6d> &w, double tolerance, int simplex[7],
                                  std::vector<Vector6d> &scratch);

        /** \brief Relative tolerance of the degenerate-set test shared by both epsilon paths. */
        constexpr double kEpsilonDegenerateTolerance = 1e-9;
        /** \brief Epsilon values <= this * max|w| are reported as 0 (both epsilon paths). */
        constexpr double kEpsilonZeroTolerance = 1e-9;
        /** \brief Visibility tolerance of the fast hull (relative to max|w|). */
        constexpr double kEpsilonVisibleTolerance = 1e-10;

        /** \brief Deleter of the workspace's Clp model (defined with the LP code). */
        void destroyClp(ClpSimplex *clp);

        /** \brief Print every contact at 17 digits (for breakdown messages). */
        void describeContacts(std::ostream &os, const std::vector<Contact> &contacts);

        /** \brief qhull reference path on prepared wrenches (degenerate test already passed). */
        double epsilonFromQhull(const std::vector<Vector6d> &w, double maxNorm,
                                const std::vector<Contact> &contacts);

        /** \brief One simplicial facet of the fast hull: plane normal . x = offset (normal unit, pointing
            out), vertices[k] is opposite neighbors[k] (the facet across the ridge without vertices[k]). */
        struct HullFacet
        {
            Vector6d normal;
            double offset;
            double pointDistance;  ///< signed distance of the point being inserted (valid for this visitStamp)
            int vertices[6];
            int neighbors[6];
            std::uint64_t visitStamp;  ///< 64-bit: never wraps
            bool visible;
            bool alive;
        };

        /** \brief A ridge on the horizon: the visible facet's slot it came from and the hidden neighbour. */
        struct HorizonRidge
        {
            int visibleFacet;
            int slot;
            int hiddenFacet;
        };

        /** \brief Open-addressing table entry pairing the new facets built around the horizon by the 4 vertices
            (packed key) of the ridge they share besides the new point; valid only for the current stamp. */
        struct RidgeKey
        {
            std::uint64_t key;
            int facet;
            int slot;
            std::uint64_t stamp;
            bool paired;
        };

        // ---- fast exact path of checkForceClosure() (validity/grasp_quality_simplex.cpp) ----

        /** \brief A force-closure LP in face form, solved by solveMarginLp():

            maximise d s.t. G lambda = 0, C^T lambda = 0, F_i lambda_i - d >= 0 (every face row of every contact),
            d >= 0, e lambda <= n_c (e sums component 0 of every contact), lambda free.

            LP3 is this form with one face row e_1 per contact and C = J in LP variables; LP2 is this form with the
            cone faces F_i and no C (checkForceClosure() solves LP2 as a FormClosureLp instead; the tests use this
            form as an independent cross-check). G must have rank 6 (checked by the caller); the columns of C may
            be dependent (J^T with any rank). */
        struct MarginLp
        {
            int contacts = 0;                  ///< n_c (>= 1)
            int perContact = 0;                ///< LP variables per contact (3 or 4); m = perContact * contacts
            const double *g = nullptr;         ///< G in LP variables, 6 x m column-major
            const double *extra = nullptr;     ///< C, m x extraColumns column-major (may be null if 0 columns)
            int extraColumns = 0;              ///< columns of C (>= 0)
            const double *faceRows = nullptr;  ///< per contact faces x perContact, row-major, contact-major
            int faces = 0;                     ///< rows of F_i (>= 1)
            int iterationLimit = 0;            ///< pivot cap (the fast path also applies its own cap, see below)
            /** \brief An upper bound of |lambda_i| / f_n,i over the cones F_i lambda_i >= 0 (sqrt(1 + max(mu_i,
                b_v)^2) for the LP2 pyramids), or 0 when F does not bound lambda (LP3). Used only for an exact
                early exit: no lambda in N(G) with e lambda = n_c and |lambda| <= coneBound n_c means d* = 0. */
            double coneBound = 0.0;
        };

        /** \brief LP2 in generator form, solved by solveFormClosureLp(). With a_i the common first component of
            contact i's unit face normals (F_i e_1 = a_i 1; a_i is the distance of the cone axis from the faces),
            F_i lambda_i >= d 1 holds exactly when lambda_i - (d / a_i) e_1 lies in cone_i = cone{s_ik}, so LP2 is

            maximise d s.t. sum_ik alpha_ik G_i s_ik + d w_d = 0, sum_ik alpha_ik + d c_d <= n_c, alpha, d >= 0

            (w_d = sum_i G_i e_1 / a_i, c_d = sum_i 1 / a_i), whose dual has only 7 variables (a wrench u and v):
            minimise n_c v s.t. (G_i s_ik) . u + v >= 0, w_d . u + c_d v >= 1, v >= 0. */
        struct FormClosureLp
        {
            int contacts = 0;                    ///< n_c (>= 1)
            int perContact = 0;                  ///< LP variables per contact (3 or 4)
            const double *g = nullptr;           ///< G in LP variables, 6 x m column-major
            const double *generators = nullptr;  ///< per contact generatorsPerContact x perContact, row-major
            int generatorsPerContact = 0;        ///< n_g (+ 2 torsional generators for soft fingers)
            const double *axisMargin = nullptr;  ///< a_i per contact (dimensionless, N per N of normal force)
            int iterationLimit = 0;              ///< pivot cap (the fast path also applies its own cap)
        };

        /** \brief Outcome of the fast LP solvers. */
        enum class MarginLpStatus
        {
            Solved,  ///< margin holds d* (>= 0), certified by a primal point, dual multipliers and the gap
            Trouble  ///< numerical trouble (see MarginLpResult::trouble): use the reference (Clp) path
        };

        /** \brief Result of the fast LP solvers. */
        struct MarginLpResult
        {
            MarginLpStatus status = MarginLpStatus::Trouble;
            double margin = 0.0;       ///< d* (N), >= 0, valid when Solved
            int iterations = 0;        ///< simplex pivots (including the pivots that bring the free variables in)
            int nullity = 0;           ///< solveMarginLp(): dim N([G; C^T]) found by the rank-revealing QR
            bool bland = false;        ///< the anti-cycling rule (Bland) was switched on
            const char *trouble = "";  ///< reason when status == Trouble (static string)
        };

        /** \brief Tolerances of the fast LP path. They are absolute: the data are O(1) (unit face rows, orthonormal
            null-space bases, constraint rows scaled to unit length, margins below 1 N). */
        struct FastLpTolerances
        {
            /** \brief A column of C whose component orthogonal to G's rows and the earlier columns of C (C's columns
                scaled to unit length) is shorter than this is dependent (dropped). */
            static constexpr double kDependentColumn = 1e-9;
            /** \brief A forced column of G^T with a residual shorter than this times its norm: trouble. */
            static constexpr double kDegenerateG = 1e-12;
            /** \brief solveMarginLp() without cone bound (LP3): |N^T e| at or below this (no internal force with a
                well-scaled normal sum): trouble. */
            static constexpr double kMinNormalGain = 1e-9;
            /** \brief LP2: an axis margin a_i at or below this (mu_i = 0 or nearly) gives d* = 0 directly
                (d* <= n_c min_i a_i, so the error is at most n_c kMinAxisMargin). */
            static constexpr double kMinAxisMargin = 1e-12;
            /** \brief Tableau entries with |alpha| <= this never block a ratio test (and never become pivots). */
            static constexpr double kPivot = 1e-9;
            /** \brief A pivot smaller than this times its column's largest entry is weak: the next-best column
                is tried instead (Dantzig mode), and the best of them is taken if all are weak. */
            static constexpr double kWeakPivot = 1e-3;
            /** \brief Pivots smaller than this (relative to the column's largest entry): trouble. */
            static constexpr double kRelativePivot = 1e-9;
            /** \brief Harris ratio test: basic slacks may become as negative as -kPrimal. */
            static constexpr double kPrimal = 1e-12;
            /** \brief Reduced costs within +-kDual count as zero (optimality test). */
            static constexpr double kDual = 1e-11;
            /** \brief Acceptance of the final certificate, recomputed from the LP data: largest violation
                max_j (A_j x - b_j), dual residual |A^T y - c| and multipliers y >= -kCertificate, duality gap at
                most kCertificate (1 + |objective|). */
            static constexpr double kCertificate = 1e-10;
            /** \brief Consecutive degenerate pivots (zero step) after which Bland's rule is used for the rest of the
                solve (guarantees termination). */
            static constexpr int kDegenerateStreak = 20;
            /** \brief Own pivot cap: kIterationsPerRow (rows + columns) + kIterationsBase. */
            static constexpr int kIterationsPerRow = 4;
            static constexpr int kIterationsBase = 50;
        };

        /** \brief Preallocated buffers of the fast LP path (grow on the largest problem, then never allocate). */
        struct FastLpScratch
        {
            std::vector<double> qr;        // m x (6 + extra) Householder vectors (column-major)
            std::vector<double> beta;      // Householder coefficients
            std::vector<double> basis;     // m x p null-space basis (column-major)
            std::vector<double> lambda0;   // m
            std::vector<double> tableau;   // (rows + 1) x (p + 1), column-major
            std::vector<double> work;      // max(m, rows, p) + 1
            std::vector<double> work2;
            std::vector<int> basic;        // variable basic in each tableau row
            std::vector<int> nonbasic;     // variable nonbasic in each tableau column
            std::vector<int> rejected;     // per column: iteration in which a weak pivot rejected it
            std::vector<double> lpA;       // inequality-form LP: rows x p constraint matrix (column-major)
            std::vector<double> lpB;       // rows: right-hand sides
            std::vector<double> lpC;       // p: objective (maximised)
            std::vector<double> lpX;       // p: feasible start, then the solution
            std::vector<double> lpY;       // rows: dual multipliers
        };

        /** \brief Fast exact solver of a MarginLp: null-space reduction of the equalities (Householder QR of
            [G^T C], C with column pivoting), normalisation e lambda = n_c, then max d s.t. d <= a_j + b_j^T z by the
            dense primal simplex (condensed tableau, Harris ratio test, Dantzig pricing with free variables first,
            Bland's rule after FastLpTolerances::kDegenerateStreak degenerate pivots) and an a-posteriori
            certificate. Never throws; allocates nothing once \a scratch has grown. */
        MarginLpResult solveMarginLp(const MarginLp &lp, FastLpScratch &scratch);

        /** \brief The dense primal simplex of the fast path on a general LP: max c^T x s.t. A x <= b, x in R^p free,
            A (rows x p, column-major), b, c and a feasible start x in scratch.lpA, lpB, lpC, lpX. On true lpX holds
            the optimum, lpY the multipliers, \a violation max_j (A_j x - b_j), all certified from the data as in
            solveMarginLp(); false: trouble (result.trouble; an infeasible start, the iteration cap, an unbounded LP,
            tiny pivots or a rejected certificate). Never throws; allocates nothing once \a scratch has grown. */
        bool solveDenseLp(int p, int rows, int iterationLimit, FastLpScratch &scratch, MarginLpResult &result,
                          double &violation);

        /** \brief Fast exact solver of a FormClosureLp: the 7-variable dual by the same dense primal simplex; the
            margin is the primal d* = n_c y_d recovered from the multipliers (within the certified gap of n_c v*).
            Never throws; allocates nothing once \a scratch has grown. */
        MarginLpResult solveFormClosureLp(const FormClosureLp &lp, FastLpScratch &scratch);
    }  // namespace detail

    /** \brief All scratch buffers of GraspQualityWorkspace. */
    struct GraspQualityWorkspace::Impl
    {
        Impl();
        ~Impl();

        std::vector<detail::ContactFrameData> frames;

        // grasp matrix in LP variables (6 x m, column-major) and LP arrays (Clp column-ordered format)
        std::vector<double> gLp;
        std::vector<double> faceRows;  // per contact: faces x components, row-major
        std::vector<int> colStart;
        std::vector<int> rowIndex;
        std::vector<double> values;
        std::vector<double> colLower, colUpper, objective, rowLower, rowUpper;
        std::unique_ptr<ClpSimplex, void (*)(ClpSimplex *)> clp;

        // epsilon
        std::vector<detail::Vector6d> wrenches;
        std::vector<detail::Vector6d> residuals;
        std::vector<detail::HullFacet> facets;
        std::vector<int> freeFacets;
        std::vector<int> stack;
        std::vector<int> visibleFacets;
        std::vector<detail::HorizonRidge> horizon;
        std::vector<int> newFacets;
        std::vector<detail::RidgeKey> keys;  // hash table, size a power of 2
        std::vector<char> inHull;
        std::uint64_t stamp = 0;  // insertion counter for visit marks and the ridge table
        std::size_t epsilonFallbacks = 0;

        // fast force-closure LPs
        detail::FastLpScratch fastLp;
        std::vector<double> jacobianLp;  // J in LP variables (torsion rows times L), m x n_q column-major
        std::vector<double> generatorRows;  // LP2 cone generators s_ik, per contact n_gen x (3|4), row-major
        std::vector<double> axisMargins;    // LP2 a_i per contact
        std::vector<double> pyramidTrig;    // cos, sin of 2 pi k / n_g, k = 0..n_g-1 (interleaved)
        std::vector<double> rankScratch;    // G^T (m x 6) for the Householder QR of the rank test
        std::size_t lpFallbacks = 0;     // LPs the fast path handed to Clp
        std::size_t fastLpSolves = 0;    // LPs the fast path solved
        std::size_t fastLpPivots = 0;    // simplex pivots of those solves
        const char *lastLpTrouble = "";  // MarginLpResult::trouble of the latest fallback (static string)
    };

    namespace detail
    {
        /** \brief The thread_local workspace used by the overloads without one. */
        GraspQualityWorkspace &threadWorkspace();
    }  // namespace detail
}  // namespace ompl_grasp

#endif
