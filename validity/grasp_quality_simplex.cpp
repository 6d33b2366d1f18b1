/* ompl_grasp: fast exact path of checkForceClosure(): LP2 and LP3 reduced to small dense LPs in inequality form
   (max c^T x s.t. A x <= b, x free) and solved by a dense primal simplex with an a-posteriori certificate.

   LP2 (detail::FormClosureLp). Every unit face normal of contact i's linearised cone has the same first component
   a_i (the cone's axis margin, F_i e_1 = a_i 1), so F_i lambda_i >= d 1 holds exactly when lambda_i - (d / a_i) e_1
   lies in the cone spanned by the generators s_ik. LP2 is therefore the standard-form LP over alpha >= 0, d >= 0
   with the 6 rows sum alpha_ik G_i s_ik + d w_d = 0 and one normalisation row, whose dual has only 7 variables:
   minimise n_c v s.t. (G_i s_ik) . u + v >= 0, w_d . u + c_d v >= 1, v >= 0 (w_d = sum_i G_i e_1 / a_i,
   c_d = sum_i 1 / a_i). It is feasible at (u, v) = (0, 1 / c_d) and bounded below by 0, and its optimum n_c v*
   is d* (strong duality); the simplex multipliers give the primal force set (alpha, d) back, which is what the
   certificate checks.

   LP3 (detail::MarginLp with one face row e_1 per contact; also usable for LP2 with the cone faces):
   1. Equalities. A Householder QR of [G^T C] (G's 6 columns forced first, then C's columns with column pivoting
      after scaling them to unit length) gives an orthonormal basis N (m x p) of N([G; C^T]).
   2. Normalisation. With d > 0 every optimum has e lambda = n_c (scaling a feasible point up by n_c / e lambda > 1
      scales d by the same factor; e lambda > 0 because d > 0 forces every f_n,i > 0). So the LP value is
      max(0, v) with v = max d s.t. lambda in N, e lambda = n_c, F lambda >= d, d free. With g = N^T e,
      lambda = lambda0 + N' z, lambda0 = n_c N g / |g|^2 (the least-norm solution) and N' an orthonormal basis of
      {lambda in N : e lambda = 0} (a Householder reflection of g applied to N).
   3. The reduced LP: v = max d s.t. d <= a_j + b_j^T z for every face row j (a = F lambda0, B = F N'): p free
      variables and one inequality per face row, feasible at z = 0, d = min_j a_j.

   The simplex (solveInequalityLp) is the textbook primal simplex on the condensed (Tucker) tableau
   basic_i = rhs_i + sum_c T_ic x_c, starting from the all-slack basis at the feasible x0 (the free variables
   nonbasic, shifted to x0): free variables enter first and never leave; Dantzig pricing, where a weak pivot
   (FastLpTolerances::kWeakPivot) makes the next-best column be tried; Harris' two-pass ratio test (largest pivot
   among the near-ties); Bland's smallest-index rule for the rest of the solve after
   FastLpTolerances::kDegenerateStreak consecutive degenerate pivots (finite termination despite the strong
   degeneracy of symmetric grasps). Every answer is certified a posteriori from the original data: the primal
   point's largest violation, the multipliers' sign and dual residual A^T y - c, and the duality gap
   b^T y - c^T x must all be below FastLpTolerances::kCertificate. Any failure (cap, unboundedness, tiny pivot,
   certificate) is reported as MarginLpStatus::Trouble, and the caller solves the LP with Clp instead.

   References: Dantzig, "Linear Programming and Extensions" (1963) ch. 9 (condensed tableau, free variables);
   Bland, "New finite pivoting rules for the simplex method", Math. Oper. Res. 2(2), 1977; Harris, "Pivot
   selection methods of the Devex LP code", Math. Programming 5, 1973; Golub & Van Loan, "Matrix Computations",
   5.2-5.4 (Householder QR with column pivoting). */
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

#include "ompl_grasp/validity/detail/grasp_quality_detail.h"

namespace ompl_grasp
{
    namespace detail
    {
        namespace
        {
            using Tol = FastLpTolerances;

            /** Grow \a v to at least \a n elements (never shrinks: no allocation once the largest size was seen). */
            double *grow(std::vector<double> &v, std::size_t n)
            {
                if (v.size() < n)
                    v.resize(n);
                return v.data();
            }

            int *grow(std::vector<int> &v, std::size_t n)
            {
                if (v.size() < n)
                    v.resize(n);
                return v.data();
            }

            MarginLpResult trouble(MarginLpResult r, const char *why)
            {
                r.status = MarginLpStatus::Trouble;
                r.trouble = why;
                return r;
            }

            MarginLpResult solved(MarginLpResult r, double margin)
            {
                r.status = MarginLpStatus::Solved;
                r.margin = std::max(0.0, margin);
                return r;
            }

            double dot(const double *x, const double *y, int n)
            {
                double s = 0.0;
                for (int i = 0; i < n; ++i)
                    s += x[i] * y[i];
                return s;
            }

            /** Apply the reflector I - beta v v^T (v of length n) to x (length n). */
            void reflect(const double *v, double beta, double *x, int n)
            {
                const double t = beta * dot(v, x, n);
                if (t != 0.0)
                    for (int i = 0; i < n; ++i)
                        x[i] -= t * v[i];
            }

            /** Exchange step of the condensed tableau (column-major, ld rows, cols columns): basic row r <-> nonbasic
                column q. New entries: T'_rq = 1/pi, T'_rj = -T_rj/pi, T'_iq = T_iq/pi, T'_ij = T_ij - T_iq T_rj/pi. */
            void exchange(double *t, int ld, int cols, int r, int q, double *colQ, double *rowR)
            {
                const double pi = t[r + static_cast<std::ptrdiff_t>(q) * ld];
                const double inv = 1.0 / pi;
                std::copy(t + static_cast<std::ptrdiff_t>(q) * ld, t + static_cast<std::ptrdiff_t>(q + 1) * ld, colQ);
                for (int c = 0; c < cols; ++c)
                    rowR[c] = t[r + static_cast<std::ptrdiff_t>(c) * ld];
                for (int c = 0; c < cols; ++c)
                {
                    if (c == q)
                        continue;
                    double *col = t + static_cast<std::ptrdiff_t>(c) * ld;
                    const double f = rowR[c] * inv;
                    if (f != 0.0)
                        for (int i = 0; i < ld; ++i)
                            col[i] -= f * colQ[i];
                    col[r] = -f;
                }
                double *col = t + static_cast<std::ptrdiff_t>(q) * ld;
                for (int i = 0; i < ld; ++i)
                    col[i] = colQ[i] * inv;
                col[r] = inv;
            }

            /** The dense primal simplex on max c^T x s.t. A x <= b, x in R^p free, with A (rows x p, column-major),
                b, c and the feasible start x0 in s.lpA, s.lpB, s.lpC, s.lpX. On success (true) s.lpX holds the
                solution, s.lpY the multipliers y >= 0 (A^T y = c) and \a violation max_j (A_j x - b_j); on trouble
                (false) result.trouble says why. result.iterations counts the pivots. */
            bool solveInequalityLp(int p, int rows, int iterationLimit, FastLpScratch &s, MarginLpResult &result,
                                   double &violation)
            {
                const int ld = rows + 1;  // tableau rows: one per constraint row, then the objective
                const int cols = p + 1;   // tableau columns: one per nonbasic variable, then the right-hand side
                double *t = grow(s.tableau, static_cast<std::size_t>(ld) * cols);
                int *basic = grow(s.basic, static_cast<std::size_t>(rows));
                int *nonbasic = grow(s.nonbasic, static_cast<std::size_t>(p));
                int *rejected = grow(s.rejected, static_cast<std::size_t>(p));  // iteration stamp of a rejected column
                double *colQ = grow(s.work, static_cast<std::size_t>(std::max(ld, p)) + 1);
                double *rowR = grow(s.work2, static_cast<std::size_t>(std::max(cols, rows)) + 1);
                double *y = grow(s.lpY, static_cast<std::size_t>(rows));
                const double *A = s.lpA.data();
                const double *b = s.lpB.data();
                const double *cost = s.lpC.data();
                double *x = s.lpX.data();
                double *rhs = t + static_cast<std::ptrdiff_t>(p) * ld;

                // variables 0..p-1: x - x0 (free), p + j: slack of row j (b_j - A_j x >= 0)
                for (int j = 0; j < rows; ++j)
                {
                    double ax = 0.0;
                    for (int k = 0; k < p; ++k)
                    {
                        const double a = A[j + static_cast<std::ptrdiff_t>(k) * rows];
                        t[j + static_cast<std::ptrdiff_t>(k) * ld] = -a;
                        ax += a * x[k];
                    }
                    const double slack = b[j] - ax;
                    if (slack < -Tol::kPrimal)
                    {
                        result.trouble = "infeasible start";
                        return false;
                    }
                    rhs[j] = std::max(slack, 0.0);
                    basic[j] = p + j;
                }
                double objective = 0.0;
                for (int k = 0; k < p; ++k)
                {
                    t[rows + static_cast<std::ptrdiff_t>(k) * ld] = cost[k];
                    objective += cost[k] * x[k];
                    nonbasic[k] = k;
                    rejected[k] = -1;
                }
                rhs[rows] = objective;

                const int cap =
                    std::min(iterationLimit, Tol::kIterationsPerRow * (rows + p) + Tol::kIterationsBase);
                int streak = 0;
                bool bland = false;
                const double inf = std::numeric_limits<double>::infinity();

                // pricing: free variables first (largest |reduced cost|), then slacks (largest positive reduced cost),
                // skipping the columns rejected in this iteration; Bland: the eligible variable of smallest index
                auto price = [&](double &dir) {
                    int q = -1;
                    double bestScore = 0.0;
                    int bestIndex = std::numeric_limits<int>::max();
                    bool bestFree = false;
                    for (int c = 0; c < p; ++c)
                    {
                        if (rejected[c] == result.iterations)
                            continue;
                        const double rc = t[rows + static_cast<std::ptrdiff_t>(c) * ld];
                        const int var = nonbasic[c];
                        const bool isFree = var < p;
                        if (!(isFree ? std::abs(rc) > Tol::kDual : rc > Tol::kDual))
                            continue;
                        bool take;
                        if (bland)
                            take = var < bestIndex;
                        else if (q >= 0 && isFree != bestFree)
                            take = isFree;
                        else
                            take = q < 0 || std::abs(rc) > bestScore;
                        if (take)
                        {
                            q = c;
                            dir = rc > 0.0 ? 1.0 : -1.0;
                            bestScore = std::abs(rc);
                            bestIndex = var;
                            bestFree = isFree;
                        }
                    }
                    return q;
                };

                // ratio test of column q over the rows whose basic variable is a slack (free basic variables never
                // block): Harris' two passes, or (Bland) the exact minimum ratio with the smallest basic index among
                // the ties. Returns the pivot row (-1: unbounded) and the column's largest |entry| in those rows.
                auto ratio = [&](int q, double dir, double &colMax) {
                    const double *col = t + static_cast<std::ptrdiff_t>(q) * ld;
                    int r = -1;
                    colMax = 0.0;
                    double theta = inf;
                    for (int i = 0; i < rows; ++i)
                    {
                        if (basic[i] < p)
                            continue;
                        const double alpha = dir * col[i];
                        colMax = std::max(colMax, std::abs(alpha));
                        if (alpha < -Tol::kPivot)
                            theta = std::min(theta, (std::max(rhs[i], 0.0) + (bland ? 0.0 : Tol::kPrimal)) / -alpha);
                    }
                    if (theta == inf)
                        return -1;
                    if (bland)
                        theta += Tol::kPrimal;
                    double bestAlpha = 0.0;
                    int bestVar = std::numeric_limits<int>::max();
                    for (int i = 0; i < rows; ++i)
                    {
                        if (basic[i] < p)
                            continue;
                        const double alpha = dir * col[i];
                        if (!(alpha < -Tol::kPivot) || std::max(rhs[i], 0.0) / -alpha > theta)
                            continue;
                        if (bland ? basic[i] < bestVar : -alpha > bestAlpha)
                        {
                            bestAlpha = -alpha;
                            bestVar = basic[i];
                            r = i;
                        }
                    }
                    return r;
                };

                for (;;)
                {
                    // choose the entering column; a weak pivot (small against its column) rejects the column for this
                    // iteration and the next-best column is tried (Dantzig only: Bland's rule must not skip columns)
                    int q = -1;
                    int r = -1;
                    double dir = 0.0;
                    int fallbackQ = -1;
                    int fallbackR = -1;
                    double fallbackDir = 0.0;
                    double fallbackQuality = -1.0;
                    for (;;)
                    {
                        double d = 0.0;
                        const int c = price(d);
                        if (c < 0)
                            break;
                        double colMax = 0.0;
                        const int row = ratio(c, d, colMax);
                        if (row < 0)
                            { result.trouble = "unbounded reduced LP"; return false; }
                        const double quality = std::abs(t[row + static_cast<std::ptrdiff_t>(c) * ld]) / colMax;
                        if (bland || quality >= Tol::kWeakPivot)
                        {
                            q = c;
                            r = row;
                            dir = d;
                            break;
                        }
                        if (quality > fallbackQuality)
                        {
                            fallbackQuality = quality;
                            fallbackQ = c;
                            fallbackR = row;
                            fallbackDir = d;
                        }
                        rejected[c] = result.iterations;
                    }
                    if (q < 0 && fallbackQ >= 0)
                    {
                        // every eligible column has a weak pivot: take the best one unless it is tiny
                        q = fallbackQ;
                        r = fallbackR;
                        dir = fallbackDir;
                    }
                    if (q < 0)
                        break;  // optimal
                    if (result.iterations >= cap)
                        { result.trouble = "iteration cap reached"; return false; }
                    const double *col = t + static_cast<std::ptrdiff_t>(q) * ld;
                    const double pivot = std::abs(col[r]);
                    if (fallbackQ >= 0 && q == fallbackQ && fallbackQuality < Tol::kRelativePivot)
                        { result.trouble = "tiny pivot"; return false; }
                    if (bland)
                    {
                        double colMax = 0.0;
                        ratio(q, dir, colMax);
                        if (pivot < Tol::kRelativePivot * colMax)
                            { result.trouble = "tiny pivot"; return false; }
                    }
                    const double step = std::max(rhs[r], 0.0) / pivot;
                    if (step <= Tol::kPrimal)
                    {
                        if (++streak >= Tol::kDegenerateStreak)
                            bland = true;
                    }
                    else
                        streak = 0;
                    exchange(t, ld, cols, r, q, colQ, rowR);
                    std::swap(basic[r], nonbasic[q]);
                    ++result.iterations;
                }
                result.bland = bland;

                // certificate from the original data: x = x0 + (x - x0), y = minus the final reduced costs of the
                // nonbasic slacks (0 for basic ones)
                for (int i = 0; i < rows; ++i)
                    if (basic[i] < p)
                        x[basic[i]] += rhs[i];
                std::fill(y, y + rows, 0.0);
                double yMin = 0.0;
                for (int k = 0; k < p; ++k)
                    if (nonbasic[k] >= p)
                    {
                        const double v = -t[rows + static_cast<std::ptrdiff_t>(k) * ld];
                        y[nonbasic[k] - p] = v;
                        yMin = std::min(yMin, v);
                    }
                violation = -std::numeric_limits<double>::infinity();
                double dualBound = 0.0;
                for (int j = 0; j < rows; ++j)
                {
                    double ax = 0.0;
                    for (int k = 0; k < p; ++k)
                        ax += A[j + static_cast<std::ptrdiff_t>(k) * rows] * x[k];
                    violation = std::max(violation, ax - b[j]);
                    dualBound += y[j] * b[j];
                }
                double residual = 0.0;
                objective = 0.0;
                for (int k = 0; k < p; ++k)
                {
                    const double *col = A + static_cast<std::ptrdiff_t>(k) * rows;
                    double sum = -cost[k];
                    for (int j = 0; j < rows; ++j)
                        sum += y[j] * col[j];
                    residual = std::max(residual, std::abs(sum));
                    objective += cost[k] * x[k];
                }
                if (!(violation <= Tol::kCertificate) || !(yMin >= -Tol::kCertificate) ||
                    !(residual <= Tol::kCertificate) ||
                    !(std::abs(dualBound - objective) <= Tol::kCertificate * (1.0 + std::abs(objective))))
                {
                    result.trouble = "certificate rejected";
                    return false;
                }
                return true;
            }
        }  // namespace

        bool solveDenseLp(int p, int rows, int iterationLimit, FastLpScratch &s, MarginLpResult &result,
                          double &violation)
        {
            if (p < 1 || rows < 1 || static_cast<int>(s.lpA.size()) < p * rows ||
                static_cast<int>(s.lpB.size()) < rows || static_cast<int>(s.lpC.size()) < p ||
                static_cast<int>(s.lpX.size()) < p)
            {
                result.trouble = "dense LP: data smaller than its dimensions";
                return false;
            }
            return solveInequalityLp(p, rows, iterationLimit, s, result, violation);
        }

        MarginLpResult solveMarginLp(const MarginLp &lp, FastLpScratch &s)
        {
            MarginLpResult result;
            const int nc = lp.contacts;
            const int per = lp.perContact;
            const int m = per * nc;
            const int nExtra = lp.extraColumns;
            const int qrCols = 6 + nExtra;
            if (nc < 1 || m < 6 || lp.faces < 1)
                return trouble(result, "problem too small");

            // ---- 1. orthonormal basis of N([G; C^T]) from a Householder QR of [G^T C] ----
            double *qr = grow(s.qr, static_cast<std::size_t>(m) * qrCols);
            double *beta = grow(s.beta, static_cast<std::size_t>(qrCols));
            double *work = grow(s.work, static_cast<std::size_t>(std::max(m, qrCols)) + 1);
            double gRowNorm[6];
            for (int k = 0; k < 6; ++k)
            {
                double *col = qr + static_cast<std::ptrdiff_t>(k) * m;
                for (int j = 0; j < m; ++j)
                    col[j] = lp.g[6 * j + k];
                gRowNorm[k] = std::sqrt(dot(col, col, m));
            }
            for (int q = 0; q < nExtra; ++q)
            {
                const double *src = lp.extra + static_cast<std::ptrdiff_t>(q) * m;
                double *col = qr + static_cast<std::ptrdiff_t>(6 + q) * m;
                const double norm = std::sqrt(dot(src, src, m));
                const double scale = norm > 0.0 ? 1.0 / norm : 0.0;
                for (int j = 0; j < m; ++j)
                    col[j] = src[j] * scale;
            }
            int rank = 0;
            for (int k = 0; k < qrCols && rank < m; ++k)
            {
                if (k >= 6)
                {
                    // column pivoting among C's columns: the largest residual below the rows already eliminated
                    int best = -1;
                    double bestNorm = Tol::kDependentColumn;
                    for (int c = k; c < qrCols; ++c)
                    {
                        const double *col = qr + static_cast<std::ptrdiff_t>(c) * m + k;
                        const double norm = std::sqrt(dot(col, col, m - k));
                        work[c] = norm;
                        if (norm > bestNorm)
                        {
                            bestNorm = norm;
                            best = c;
                        }
                    }
                    if (best < 0)
                        break;  // every remaining column of C depends on the earlier ones
                    if (best != k)
                        std::swap_ranges(qr + static_cast<std::ptrdiff_t>(k) * m,
                                         qr + static_cast<std::ptrdiff_t>(k + 1) * m,
                                         qr + static_cast<std::ptrdiff_t>(best) * m);
                }
                double *v = qr + static_cast<std::ptrdiff_t>(k) * m + k;
                const int len = m - k;
                const double alpha = std::sqrt(dot(v, v, len));
                if (k < 6 && !(alpha > Tol::kDegenerateG * gRowNorm[k]))
                    return trouble(result, "rows of G numerically dependent");
                const double x0 = v[0];
                const double sign = x0 >= 0.0 ? 1.0 : -1.0;
                v[0] = x0 + sign * alpha;
                beta[k] = 1.0 / (alpha * (alpha + std::abs(x0)));
                for (int c = k + 1; c < qrCols; ++c)
                    reflect(v, beta[k], qr + static_cast<std::ptrdiff_t>(c) * m + k, len);
                ++rank;
            }
            const int p = m - rank;
            result.nullity = p;
            if (p == 0)
                return solved(result, 0.0);  // lambda = 0 is the only equilibrating force: d* = 0

            double *basis = grow(s.basis, static_cast<std::size_t>(m) * p);
            std::fill(basis, basis + static_cast<std::ptrdiff_t>(m) * p, 0.0);
            for (int c = 0; c < p; ++c)
                basis[static_cast<std::ptrdiff_t>(c) * m + rank + c] = 1.0;
            for (int k = rank - 1; k >= 0; --k)
            {
                const double *v = qr + static_cast<std::ptrdiff_t>(k) * m + k;
                for (int c = 0; c < p; ++c)
                    reflect(v, beta[k], basis + static_cast<std::ptrdiff_t>(c) * m + k, m - k);
            }

            // ---- 2. normalisation e lambda = n_c: lambda = lambda0 + N' z ----
            double *g = grow(s.work2, static_cast<std::size_t>(std::max(p, m)) + 1);
            double gNorm2 = 0.0;
            for (int c = 0; c < p; ++c)
            {
                const double *col = basis + static_cast<std::ptrdiff_t>(c) * m;
                double sum = 0.0;
                for (int i = 0; i < nc; ++i)
                    sum += col[per * i];
                g[c] = sum;
                gNorm2 += sum * sum;
            }
            const double gNorm = std::sqrt(gNorm2);
            if (lp.coneBound > 0.0)
            {
                // |lambda| >= n_c / |g| for every lambda in N with e lambda = n_c, but |lambda| <= coneBound n_c
                // when F lambda >= d > 0: no such lambda if |g| coneBound < 1 (exact exit, d* = 0)
                if (gNorm * lp.coneBound < 1.0 - 1e-9)
                    return solved(result, 0.0);
            }
            else if (!(gNorm > Tol::kMinNormalGain))
                return trouble(result, "no internal force with a well-scaled normal sum");
            double *lambda0 = grow(s.lambda0, static_cast<std::size_t>(m));
            for (int j = 0; j < m; ++j)
            {
                double sum = 0.0;
                for (int c = 0; c < p; ++c)
                    sum += basis[static_cast<std::ptrdiff_t>(c) * m + j] * g[c];
                lambda0[j] = sum * (nc / gNorm2);
            }
            // N' = columns 1..p-1 of N H, H = I - betaG v v^T the reflector with H g = -+|g| e_1
            const int nz = p - 1;
            if (nz > 0)
            {
                const double g0 = g[0];
                const double sign = g0 >= 0.0 ? 1.0 : -1.0;
                g[0] = g0 + sign * gNorm;  // g now holds the reflector vector v
                const double betaG = 1.0 / (gNorm * (gNorm + std::abs(g0)));
                double *u = work;  // u = N v
                for (int j = 0; j < m; ++j)
                {
                    double sum = 0.0;
                    for (int c = 0; c < p; ++c)
                        sum += basis[static_cast<std::ptrdiff_t>(c) * m + j] * g[c];
                    u[j] = sum;
                }
                for (int c = 1; c < p; ++c)
                {
                    double *col = basis + static_cast<std::ptrdiff_t>(c) * m;
                    const double f = betaG * g[c];
                    for (int j = 0; j < m; ++j)
                        col[j] -= f * u[j];
                }
            }

            // ---- 3. reduced LP: x = (d, z), maximise d s.t. d - b_j^T z <= a_j (a = F lambda0, B = F N') ----
            const int rows = lp.faces * nc;
            const int vars = nz + 1;
            double *A = grow(s.lpA, static_cast<std::size_t>(rows) * vars);
            double *rhsB = grow(s.lpB, static_cast<std::size_t>(rows));
            double *c = grow(s.lpC, static_cast<std::size_t>(vars));
            double *x = grow(s.lpX, static_cast<std::size_t>(vars));
            for (int i = 0; i < nc; ++i)
                for (int f = 0; f < lp.faces; ++f)
                {
                    const int row = lp.faces * i + f;
                    const double *fr = lp.faceRows + static_cast<std::ptrdiff_t>(row) * per;
                    rhsB[row] = dot(fr, lambda0 + per * i, per);
                    A[row] = 1.0;
                    for (int k = 0; k < nz; ++k)
                        A[row + static_cast<std::ptrdiff_t>(k + 1) * rows] =
                            -dot(fr, basis + static_cast<std::ptrdiff_t>(k + 1) * m + per * i, per);
                }
            double d0 = rhsB[0];
            for (int j = 1; j < rows; ++j)
                d0 = std::min(d0, rhsB[j]);
            std::fill(c, c + vars, 0.0);
            c[0] = 1.0;
            std::fill(x, x + vars, 0.0);
            x[0] = d0;
            double violation = 0.0;
            if (!solveInequalityLp(vars, rows, lp.iterationLimit, s, result, violation))
                return trouble(result, result.trouble);
            // the best d for the final z: min_j (a_j + b_j^T z) = d - max_j (A_j x - b_j), attained exactly
            return solved(result, s.lpX[0] - violation);
        }

        MarginLpResult solveFormClosureLp(const FormClosureLp &lp, FastLpScratch &s)
        {
            MarginLpResult result;
            const int nc = lp.contacts;
            const int per = lp.perContact;
            const int gens = lp.generatorsPerContact;
            if (nc < 1 || gens < 1 || (per != 3 && per != 4))
                return trouble(result, "problem too small");
            double minMargin = std::numeric_limits<double>::infinity();
            for (int i = 0; i < nc; ++i)
                minMargin = std::min(minMargin, lp.axisMargin[i]);
            if (!(minMargin > Tol::kMinAxisMargin))
                return solved(result, 0.0);  // d* <= n_c min_i a_i (exactly 0 when some mu_i = 0)

            // rows: one per generator, the d row, the v row; x = (u, v); every row scaled to unit length
            const int rows = nc * gens + 2;
            const int vars = 7;
            double *A = grow(s.lpA, static_cast<std::size_t>(rows) * vars);
            double *b = grow(s.lpB, static_cast<std::size_t>(rows));
            double *c = grow(s.lpC, static_cast<std::size_t>(vars));
            double *x = grow(s.lpX, static_cast<std::size_t>(vars));
            double wd[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
            double cd = 0.0;
            for (int i = 0; i < nc; ++i)
            {
                const double *gi = lp.g + static_cast<std::ptrdiff_t>(6) * per * i;  // 6 x per block
                const double inv = 1.0 / lp.axisMargin[i];
                for (int r = 0; r < 6; ++r)
                    wd[r] += gi[r] * inv;
                cd += inv;
                for (int k = 0; k < gens; ++k)
                {
                    const int row = gens * i + k;
                    const double *sk = lp.generators + static_cast<std::ptrdiff_t>(row) * per;
                    double w[6];
                    double norm2 = 1.0;
                    for (int r = 0; r < 6; ++r)
                    {
                        double sum = 0.0;
                        for (int comp = 0; comp < per; ++comp)
                            sum += gi[6 * comp + r] * sk[comp];
                        w[r] = sum;
                        norm2 += sum * sum;
                    }
                    const double sigma = 1.0 / std::sqrt(norm2);
                    for (int r = 0; r < 6; ++r)
                        A[row + static_cast<std::ptrdiff_t>(r) * rows] = -w[r] * sigma;
                    A[row + static_cast<std::ptrdiff_t>(6) * rows] = -sigma;
                    b[row] = 0.0;
                }
            }
            const int dRow = nc * gens;
            const int vRow = dRow + 1;
            double norm2 = cd * cd;
            for (int r = 0; r < 6; ++r)
                norm2 += wd[r] * wd[r];
            const double sigmaD = 1.0 / std::sqrt(norm2);
            for (int r = 0; r < 6; ++r)
            {
                A[dRow + static_cast<std::ptrdiff_t>(r) * rows] = -wd[r] * sigmaD;
                A[vRow + static_cast<std::ptrdiff_t>(r) * rows] = 0.0;
            }
            A[dRow + static_cast<std::ptrdiff_t>(6) * rows] = -cd * sigmaD;
            A[vRow + static_cast<std::ptrdiff_t>(6) * rows] = -1.0;
            b[dRow] = -sigmaD;
            b[vRow] = 0.0;
            std::fill(c, c + vars, 0.0);
            c[6] = -1.0;
            std::fill(x, x + vars, 0.0);
            x[6] = 1.0 / cd;
            double violation = 0.0;
            if (!solveInequalityLp(vars, rows, lp.iterationLimit, s, result, violation))
                return trouble(result, result.trouble);
            // the primal LP2 solution from the multipliers and the row scales sigma (alpha_ik = n_c sigma_ik y_ik,
            // d = n_c sigma_d y_d); the certificate bounds d's distance from the dual value n_c v
            return solved(result, nc * s.lpY[dRow] * sigmaD);
        }
    }  // namespace detail
}  // namespace ompl_grasp
