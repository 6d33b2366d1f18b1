/* Tests for the fast exact LP path of checkForceClosure() against the Clp reference path (checkForceClosureClp). */
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/validity/detail/grasp_quality_detail.h"
#include "ompl_grasp/validity/grasp_quality.h"

using namespace ompl_grasp;

namespace
{
    Eigen::Vector3d randomUnit(ompl::RNG &rng)
    {
        Eigen::Vector3d v(rng.gaussian01(), rng.gaussian01(), rng.gaussian01());
        return v.normalized();
    }

    Contact sphereContact(Eigen::Vector3d d, double mu, double r = 0.05)
    {
        d.normalize();
        Contact c;
        c.position = r * d;
        c.normal = -d;
        c.mu = mu;
        return c;
    }

    /** Random contacts on an ellipsoid (radii 3-6 cm), normals perturbed from the inward radial direction, contacts
        clustered about a random axis by a random amount: roughly half of the sets are frictional form closure. */
    std::vector<Contact> randomContacts(ompl::RNG &rng, int count)
    {
        const Eigen::Vector3d radii(rng.uniformReal(0.03, 0.06), rng.uniformReal(0.03, 0.06),
                                    rng.uniformReal(0.03, 0.06));
        const double spread = rng.uniformReal(0.3, 1.0);
        const Eigen::Vector3d axis = randomUnit(rng);
        std::vector<Contact> cs;
        for (int i = 0; i < count; ++i)
        {
            Eigen::Vector3d d = randomUnit(rng);
            d = (spread * d + (1.0 - spread) * axis).normalized();
            Contact c;
            c.position = radii.cwiseProduct(d);
            c.normal = (-d + 0.3 * randomUnit(rng) * rng.uniformReal(0.0, 1.0)).normalized();
            if (c.normal.dot(d) > -0.2)
                c.normal = -d;
            c.mu = rng.uniformReal(0.05, 1.2);
            if (rng.uniform01() < 0.3)
                c.tangent = randomUnit(rng).cross(c.normal);
            cs.push_back(c);
        }
        return cs;
    }

    ForceClosureOptions randomOptions(ompl::RNG &rng, int i)
    {
        ForceClosureOptions o;
        o.model = i % 2 == 0 ? ContactModel::SoftFinger : ContactModel::PointWithFriction;
        const int sides[] = {3, 4, 5, 6, 8, 12};
        o.pyramidSides = sides[rng.uniformInt(0, 5)];
        o.torsionalFriction = rng.uniformReal(0.02, 0.5);
        o.center = 0.01 * randomUnit(rng) * rng.uniform01();
        o.torqueScale = rng.uniform01() < 0.5 ? 0.0 : rng.uniformReal(0.02, 0.2);
        return o;
    }

    /** Agreement statistics of one comparison run. */
    struct Agreement
    {
        int sets = 0;
        int closure = 0;
        int noClosure = 0;
        double worstRelative = 0.0;

        void add(double fast, double reference)
        {
            worstRelative = std::max(worstRelative, std::abs(fast - reference) / std::max(1.0, std::abs(reference)));
        }

        std::string text() const
        {
            std::ostringstream os;
            os << sets << " sets, " << closure << " closure, " << noClosure << " not, worst relative difference "
               << worstRelative;
            return os.str();
        }
    };

    /** The fast and the Clp path agree on \a cs with \a o: rank, margins (1e-9 relative) and both decisions. */
    void expectAgreement(const std::vector<Contact> &cs, const ForceClosureOptions &o, GraspQualityWorkspace &fastWs,
                         GraspQualityWorkspace &clpWs, Agreement &stats, const std::string &what)
    {
        const ForceClosureResult fast = checkForceClosure(cs, o, fastWs);
        const ForceClosureResult clp = checkForceClosureClp(cs, o, clpWs);
        EXPECT_EQ(fast.rankG, clp.rankG) << what;
        EXPECT_NEAR(fast.formClosureMargin, clp.formClosureMargin, 1e-9 * std::max(1.0, clp.formClosureMargin))
            << what;
        EXPECT_NEAR(fast.internalForceMargin, clp.internalForceMargin, 1e-9 * std::max(1.0, clp.internalForceMargin))
            << what;
        EXPECT_EQ(fast.frictionalFormClosure, clp.frictionalFormClosure) << what;
        EXPECT_EQ(fast.forceClosure, clp.forceClosure) << what;
        stats.add(fast.formClosureMargin, clp.formClosureMargin);
        stats.add(fast.internalForceMargin, clp.internalForceMargin);
        ++stats.sets;
        (clp.forceClosure ? stats.closure : stats.noClosure)++;
    }

    Eigen::MatrixXd nullSpace(const Eigen::MatrixXd &a)
    {
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
        const Eigen::Index rank = (svd.singularValues().array() > 1e-10 * svd.singularValues()(0)).count();
        return svd.matrixV().rightCols(a.cols() - rank);
    }
}  // namespace

TEST(ForceClosureFastLp, MatchesClpOnRandomSets)
{
    ompl::RNG rng(4242);
    GraspQualityWorkspace fastWs;
    GraspQualityWorkspace clpWs;
    Agreement stats;
    for (int i = 0; i < 800; ++i)
    {
        const int count = 2 + i % 7;  // 2..8 contacts
        const auto cs = randomContacts(rng, count);
        const ForceClosureOptions o = randomOptions(rng, i / 7);
        expectAgreement(cs, o, fastWs, clpWs, stats, "set " + std::to_string(i));
    }
    EXPECT_GT(stats.closure, 200);
    EXPECT_GT(stats.noClosure, 200);
    EXPECT_EQ(detail::forceClosureFallbackCount(fastWs), 0u);  // every LP really went through the fast path
    EXPECT_GT(detail::forceClosureFastSolveCount(fastWs), 500u);
    EXPECT_EQ(detail::forceClosureFastSolveCount(clpWs), 0u);  // and the reference never did
    RecordProperty("agreement", stats.text());
}

TEST(ForceClosureFastLp, MatchesClpWithHandJacobians)
{
    // Jacobians of every kind: random with n_q from 0 to more than m - 6 (N(G) and N(J^T) meet in a subspace of any
    // dimension, including 0), with duplicated and zero columns (rank-deficient J^T), G^T plus random columns
    // (every internal force uncontrollable but some), and columns in N(G) (controllable internal forces).
    ompl::RNG rng(777);
    GraspQualityWorkspace fastWs;
    GraspQualityWorkspace clpWs;
    Agreement stats;
    int lp3Closure = 0;
    int lp3NoClosure = 0;
    for (int i = 0; i < 600; ++i)
    {
        const int count = 2 + i % 7;
        const auto cs = randomContacts(rng, count);
        ForceClosureOptions o = randomOptions(rng, i / 7);
        const int per = o.model == ContactModel::SoftFinger ? 4 : 3;
        const int m = per * count;
        Eigen::MatrixXd jac;
        const int kind = i % 4;
        const int nq = rng.uniformInt(0, m);
        if (kind == 0)
            jac = Eigen::MatrixXd::Random(m, nq);
        else if (kind == 1)
        {
            jac = Eigen::MatrixXd::Random(m, nq + 3);
            if (nq > 0)
            {
                jac.col(nq) = jac.col(0) * 3.0;                  // duplicate direction
                jac.col(nq + 1) = jac.col(0) - 0.5 * jac.col(nq - 1);  // dependent combination
            }
            jac.col(nq + 2).setZero();
        }
        else if (kind == 2)
        {
            const Eigen::MatrixXd g = graspMatrix(cs, o.center, o.model);
            jac.resize(m, 6 + nq / 2);
            jac << g.transpose(), Eigen::MatrixXd::Random(m, nq / 2);
        }
        else
        {
            const Eigen::MatrixXd n = nullSpace(graspMatrix(cs, o.center, o.model));
            const int take = std::min<int>(static_cast<int>(n.cols()), rng.uniformInt(0, static_cast<int>(n.cols())));
            jac = n.leftCols(take) * 10.0;  // joint units are arbitrary
        }
        o.handJacobian = &jac;
        expectAgreement(cs, o, fastWs, clpWs, stats, "set " + std::to_string(i) + " kind " + std::to_string(kind));
        const ForceClosureResult r = checkForceClosure(cs, o, fastWs);
        if (r.frictionalFormClosure)  // LP3 ran
            (r.forceClosure ? lp3Closure : lp3NoClosure)++;
    }
    EXPECT_GT(lp3Closure, 50);
    EXPECT_GT(lp3NoClosure, 50);
    EXPECT_EQ(detail::forceClosureFallbackCount(fastWs), 0u);
    RecordProperty("agreement", stats.text() + ", LP3 ran " + std::to_string(lp3Closure + lp3NoClosure) +
                                    " times (" + std::to_string(lp3Closure) + " closure)");
}

TEST(ForceClosureFastLp, SymmetricDegenerateGraspsNeedNoFallback)
{
    // Highly degenerate LPs: at the symmetric optimum every face of every cone is at the same distance, so every
    // constraint is active; pivots are all degenerate and the anti-cycling rule must terminate.
    GraspQualityWorkspace fastWs;
    GraspQualityWorkspace clpWs;
    Agreement stats;
    for (int sides : {3, 4, 6, 8, 16, 32})
        for (ContactModel model : {ContactModel::PointWithFriction, ContactModel::SoftFinger})
        {
            ForceClosureOptions o;
            o.model = model;
            o.pyramidSides = sides;
            std::vector<Contact> octahedral;
            for (int k = 0; k < 3; ++k)
                for (int s = -1; s <= 1; s += 2)
                {
                    Contact c = sphereContact(s * Eigen::Vector3d::Unit(k), 0.6, 0.04);
                    c.tangent = Eigen::Vector3d::Unit((k + 1) % 3);
                    octahedral.push_back(c);
                }
            std::vector<Contact> equator;
            for (int k = 0; k < 5; ++k)
                equator.push_back(sphereContact({std::cos(0.4 * M_PI * k), std::sin(0.4 * M_PI * k), 0.0}, 0.4));
            const std::vector<Contact> tetra = {sphereContact({1, 1, 1}, 0.3), sphereContact({1, -1, -1}, 0.3),
                                                sphereContact({-1, 1, -1}, 0.3), sphereContact({-1, -1, 1}, 0.3)};
            const std::vector<Contact> *sets[] = {&octahedral, &equator, &tetra};
            for (const std::vector<Contact> *cs : sets)
                expectAgreement(*cs, o, fastWs, clpWs, stats, "sides " + std::to_string(sides));
        }
    EXPECT_EQ(detail::forceClosureFallbackCount(fastWs), 0u);
    RecordProperty("agreement", stats.text());
}

TEST(ForceClosureFastLp, ClpPathPassesTheTextbookCases)
{
    // The reference path gives the closed-form margins of test_grasp_quality.cpp's textbook grasps too.
    const std::vector<Contact> tetra = {sphereContact({1, 1, 1}, 0.5), sphereContact({1, -1, -1}, 0.5),
                                        sphereContact({-1, 1, -1}, 0.5), sphereContact({-1, -1, 1}, 0.5)};
    const double r = 0.5 * std::cos(M_PI / 8);
    ForceClosureOptions point;
    point.model = ContactModel::PointWithFriction;
    const ForceClosureResult p = checkForceClosureClp(tetra, point);
    EXPECT_TRUE(p.forceClosure);
    EXPECT_NEAR(p.formClosureMargin, r / std::sqrt(1 + r * r), 1e-9);
    const ForceClosureResult s = checkForceClosureClp(tetra);
    EXPECT_NEAR(s.formClosureMargin, r * 0.1 / std::sqrt(r * r * 0.01 + 0.01 + r * r), 1e-9);
    GraspQualityWorkspace ws;
    const ForceClosureResult f = checkForceClosure(tetra, point, ws);
    EXPECT_NEAR(f.formClosureMargin, r / std::sqrt(1 + r * r), 1e-12);
    EXPECT_EQ(detail::forceClosureFallbackCount(ws), 0u);
}

TEST(ForceClosureFastLp, IterationCapFallsBackToClp)
{
    // lpIterationLimit caps the fast path too: with a cap of 1 pivot the fast path stops and hands the LP to Clp,
    // which needs more and reports the failure as ompl_grasp::Error (never as "no closure").
    std::vector<Contact> cs;
    for (int k = 0; k < 5; ++k)
        cs.push_back(sphereContact({std::cos(0.4 * M_PI * k), std::sin(0.4 * M_PI * k), 0.3 * (k % 2)}, 0.7));
    ForceClosureOptions o;
    o.lpIterationLimit = 1;
    GraspQualityWorkspace ws;
    try
    {
        checkForceClosure(cs, o, ws);
        ADD_FAILURE() << "expected ompl_grasp::Error";
    }
    catch (const Error &e)
    {
        EXPECT_NE(std::string(e.what()).find("Clp did not solve LP2"), std::string::npos) << e.what();
    }
    EXPECT_EQ(detail::forceClosureFallbackCount(ws), 1u);
    // a generous limit: both paths solve, no further fallback
    o.lpIterationLimit = 10000;
    const ForceClosureResult fast = checkForceClosure(cs, o, ws);
    EXPECT_NEAR(fast.formClosureMargin, checkForceClosureClp(cs, o).formClosureMargin, 1e-9);
    EXPECT_EQ(detail::forceClosureFallbackCount(ws), 1u);
}

TEST(ForceClosureFastLp, SolverReportsTroubleInsteadOfWrongAnswers)
{
    // detail::solveMarginLp on its own: rank-deficient G is refused (the caller checks rank(G) = 6 first), and a
    // tiny iteration limit is reported as trouble.
    detail::FastLpScratch scratch;
    const std::vector<Contact> cs = {sphereContact({1, 0, 0}, 0.5), sphereContact({-1, 0, 0}, 0.5),
                                     sphereContact({0, 1, 0}, 0.5)};
    const Eigen::MatrixXd g = graspMatrix(cs, Eigen::Vector3d::Zero(), ContactModel::PointWithFriction, 0.05);
    const double r = 0.5 * std::cos(M_PI / 4);
    std::vector<double> faces;
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 4; ++k)
        {
            const double phi = (2 * k + 1) * M_PI / 4;
            const double inv = 1.0 / std::sqrt(r * r + 1);
            faces.insert(faces.end(), {r * inv, -std::cos(phi) * inv, -std::sin(phi) * inv});
        }
    detail::MarginLp lp;
    lp.contacts = 3;
    lp.perContact = 3;
    lp.g = g.data();
    lp.faceRows = faces.data();
    lp.faces = 4;
    lp.iterationLimit = 10000;
    lp.coneBound = std::sqrt(1.25);
    detail::MarginLpResult res = detail::solveMarginLp(lp, scratch);
    ASSERT_EQ(res.status, detail::MarginLpStatus::Solved) << res.trouble;
    EXPECT_EQ(res.nullity, 3);
    EXPECT_NEAR(res.margin, checkForceClosureClp(cs, [] {
                                ForceClosureOptions o;
                                o.model = ContactModel::PointWithFriction;
                                o.pyramidSides = 4;
                                o.torqueScale = 0.05;
                                return o;
                            }())
                                .formClosureMargin,
                1e-9);
    lp.iterationLimit = 0;
    res = detail::solveMarginLp(lp, scratch);
    EXPECT_EQ(res.status, detail::MarginLpStatus::Trouble);
    EXPECT_STREQ(res.trouble, "iteration cap reached");
    Eigen::MatrixXd flat = g;
    flat.row(5) = flat.row(4);  // rank 5
    lp.g = flat.data();
    lp.iterationLimit = 10000;
    res = detail::solveMarginLp(lp, scratch);
    EXPECT_EQ(res.status, detail::MarginLpStatus::Trouble);
    EXPECT_STREQ(res.trouble, "rows of G numerically dependent");
}
