/* Tests for ompl_grasp/validity/grasp_quality.h: grasp matrix, force-closure LPs, epsilon, Harada. */
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <gtest/gtest.h>
#include <ompl/util/RandomNumbers.h>

#include "ompl_grasp/Error.h"
#include "ompl_grasp/validity/grasp_quality.h"
#include "../test_common.h"

#include "contact_sets.h"

using namespace ompl_grasp;

namespace
{
    const double kNaN = std::numeric_limits<double>::quiet_NaN();
    const double kInf = std::numeric_limits<double>::infinity();

    /** Contact on a sphere of radius r about the origin in direction d, normal pointing to the centre. */
    Contact sphereContact(Eigen::Vector3d d, double mu, double r = 0.05)
    {
        d.normalize();
        Contact c;
        c.position = r * d;
        c.normal = -d;
        c.mu = mu;
        return c;
    }

    std::vector<Contact> equator3(double mu)
    {
        std::vector<Contact> cs;
        for (int k = 0; k < 3; ++k)
        {
            const double a = 2.0 * M_PI * k / 3.0;
            cs.push_back(sphereContact({std::cos(a), std::sin(a), 0.0}, mu));
        }
        return cs;
    }

    std::vector<Contact> tetrahedral(double mu)
    {
        return {sphereContact({1, 1, 1}, mu), sphereContact({1, -1, -1}, mu), sphereContact({-1, 1, -1}, mu),
                sphereContact({-1, -1, 1}, mu)};
    }

    /** Four contacts on the lower cap (polar angle 30 deg from the south pole): every normal has n_z >= cos 30 deg
        and with mu = 0.5 every cone edge stays in the open half-space z > 0. */
    std::vector<Contact> oneSided(double mu)
    {
        std::vector<Contact> cs;
        const double polar = M_PI / 6.0;
        for (int k = 0; k < 4; ++k)
        {
            const double a = 2.0 * M_PI * k / 4.0;
            cs.push_back(sphereContact({std::sin(polar) * std::cos(a), std::sin(polar) * std::sin(a), -std::cos(polar)},
                                       mu));
        }
        return cs;
    }

    /** Six contacts on the coordinate axes (sphere radius r, centre 0), tangents along the next axis, so that
        with 4 cone edges the friction directions are exactly the other two axes. */
    std::vector<Contact> octahedral(double mu, double r)
    {
        std::vector<Contact> cs;
        for (int k = 0; k < 3; ++k)
            for (int s = -1; s <= 1; s += 2)
            {
                Contact c = sphereContact(s * Eigen::Vector3d::Unit(k), mu, r);
                c.tangent = Eigen::Vector3d::Unit((k + 1) % 3);
                cs.push_back(c);
            }
        return cs;
    }

    ForceClosureOptions pointOptions()
    {
        ForceClosureOptions o;
        o.model = ContactModel::PointWithFriction;
        return o;
    }

    /** Largest possible LP2 margin for point contacts: the distance of the cone axis (1, 0, 0) from a face of the
        n_g-sided pyramid, r / sqrt(1 + r^2) with r = mu cos(pi / n_g); reached when unit normal forces alone are
        in equilibrium (then the mean normal force is 1 and every force is on its cone axis). */
    double pointAxisMargin(double mu, int sides)
    {
        const double r = mu * std::cos(M_PI / sides);
        return r / std::sqrt(1.0 + r * r);
    }

    /** The same for soft fingers: r b / sqrt(r^2 b^2 + b^2 + r^2) (b = torsional coefficient). */
    double softAxisMargin(double mu, int sides, double b)
    {
        const double r = mu * std::cos(M_PI / sides);
        return r * b / std::sqrt(r * r * b * b + b * b + r * r);
    }

    Eigen::Matrix3d randomRotation(ompl::RNG &rng)
    {
        double q[4];
        rng.quaternion(q);
        return Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
    }

    Eigen::Vector3d randomUnit(ompl::RNG &rng)
    {
        Eigen::Vector3d v(rng.gaussian01(), rng.gaussian01(), rng.gaussian01());
        return v.normalized();
    }

    /** Apply the rigid motion x -> R x + t to contacts (positions, normals, tangents). */
    std::vector<Contact> transformed(const std::vector<Contact> &cs, const Eigen::Matrix3d &rot,
                                     const Eigen::Vector3d &trans)
    {
        std::vector<Contact> out = cs;
        for (Contact &c : out)
        {
            c.position = rot * c.position + trans;
            c.normal = rot * c.normal;
            c.tangent = rot * c.tangent;
        }
        return out;
    }

    /** Random contact set on an ellipsoid (radii 3-6 cm), normals perturbed from the inward radial direction;
        about half of these sets are force closure. */
    std::vector<Contact> randomContacts(ompl::RNG &rng, int count)
    {
        const Eigen::Vector3d radii(rng.uniformReal(0.03, 0.06), rng.uniformReal(0.03, 0.06),
                                    rng.uniformReal(0.03, 0.06));
        const double spread = rng.uniformReal(0.3, 1.0);  // 0: contacts clustered, 1: all around
        const Eigen::Vector3d axis = randomUnit(rng);
        std::vector<Contact> cs;
        for (int i = 0; i < count; ++i)
        {
            Eigen::Vector3d d = randomUnit(rng);
            d = (spread * d + (1.0 - spread) * axis).normalized();
            Contact c;
            c.position = radii.cwiseProduct(d);
            c.normal = (-d + 0.3 * Eigen::Vector3d(rng.gaussian01(), rng.gaussian01(), rng.gaussian01()))
                           .normalized();
            if (c.normal.dot(d) > -0.2)
                c.normal = -d;
            c.mu = rng.uniformReal(0.1, 1.0);
            cs.push_back(c);
        }
        return cs;
    }

    void expectError(const std::function<void()> &f, const std::string &fragment)
    {
        try
        {
            f();
            ADD_FAILURE() << "expected ompl_grasp::Error containing \"" << fragment << "\"";
        }
        catch (const Error &e)
        {
            EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
                << "message \"" << e.what() << "\" lacks \"" << fragment << "\"";
        }
    }

    Eigen::MatrixXd nullSpace(const Eigen::MatrixXd &a)
    {
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
        const Eigen::Index rank = (svd.singularValues().array() > 1e-10 * svd.singularValues()(0)).count();
        return svd.matrixV().rightCols(a.cols() - rank);
    }
}  // namespace

// ---------------------------------------------------------------------------------------------------------------
// Contact frames and grasp matrix

TEST(ContactFrame, OrthonormalRightHandedAndDeterministic)
{
    ompl::RNG rng(11);
    for (int i = 0; i < 200; ++i)
    {
        Contact c;
        c.normal = randomUnit(rng) * rng.uniformReal(0.5, 3.0);  // any length is normalised
        const Eigen::Matrix3d f = contactFrame(c);
        EXPECT_NEAR((f.transpose() * f - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);
        EXPECT_NEAR(f.determinant(), 1.0, 1e-14);
        EXPECT_NEAR((f.col(0) - c.normal.normalized()).norm(), 0.0, 1e-15);
        EXPECT_NEAR((f.col(0).cross(f.col(1)) - f.col(2)).norm(), 0.0, 1e-14);  // o = n x t
    }
    Contact z;
    z.normal = Eigen::Vector3d::UnitZ();
    const Eigen::Matrix3d f = contactFrame(z);
    EXPECT_NEAR((f.col(1) - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-15);
    EXPECT_NEAR((f.col(2) - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-15);
}

TEST(ContactFrame, ExplicitTangentIsProjected)
{
    Contact c;
    c.normal = Eigen::Vector3d(0, 0, 2);
    c.tangent = Eigen::Vector3d(1, 1, 5);  // projected onto the xy-plane and normalised
    const Eigen::Matrix3d f = contactFrame(c);
    EXPECT_NEAR((f.col(1) - Eigen::Vector3d(1, 1, 0).normalized()).norm(), 0.0, 1e-15);
    EXPECT_NEAR((f.col(2) - Eigen::Vector3d(-1, 1, 0).normalized()).norm(), 0.0, 1e-15);
}

TEST(GraspMatrix, ColumnsMapContactForcesToWrenches)
{
    ompl::RNG rng(5);
    const std::vector<Contact> cs = randomContacts(rng, 3);
    const Eigen::Vector3d center(0.01, -0.02, 0.005);
    const double L = 0.07;
    const Eigen::MatrixXd gp = graspMatrix(cs, center, ContactModel::PointWithFriction, L);
    const Eigen::MatrixXd gs = graspMatrix(cs, center, ContactModel::SoftFinger, L);
    const Eigen::MatrixXd g1 = graspMatrix(cs, center, ContactModel::SoftFinger);
    ASSERT_EQ(gp.rows(), 6);
    ASSERT_EQ(gp.cols(), 9);
    ASSERT_EQ(gs.cols(), 12);
    for (std::size_t i = 0; i < cs.size(); ++i)
    {
        const Eigen::Matrix3d f = contactFrame(cs[i]);
        const Eigen::Vector3d lambda(rng.uniformReal(0, 2), rng.uniformReal(-1, 1), rng.uniformReal(-1, 1));
        const double torsion = rng.uniformReal(-0.01, 0.01);  // N m
        const Eigen::Vector3d force = f * lambda;
        const Eigen::Vector3d torque = (cs[i].position - center).cross(force) + torsion * f.col(0);
        Eigen::Matrix<double, 6, 1> expected;
        expected << force, torque / L;
        const Eigen::Index i3 = static_cast<Eigen::Index>(3 * i);
        const Eigen::Index i4 = static_cast<Eigen::Index>(4 * i);
        EXPECT_NEAR((gs.middleCols(i4, 3) * lambda + gs.col(i4 + 3) * torsion - expected).norm(), 0.0, 1e-14);
        expected.tail<3>() = (cs[i].position - center).cross(force) / L;
        EXPECT_NEAR((gp.middleCols(i3, 3) * lambda - expected).norm(), 0.0, 1e-14);
        // L = 1 m overload: physical torques
        EXPECT_NEAR((g1.col(i4 + 3).tail<3>() - f.col(0)).norm(), 0.0, 1e-15);
    }
}

// ---------------------------------------------------------------------------------------------------------------
// checkForceClosure: textbook grasps

TEST(ForceClosure, ThreeContactsOnEquator)
{
    // Three contacts 120 deg apart on a sphere's equator, normals through the centre, mu = 0.5. Equal unit normal
    // forces are in equilibrium and lie on every cone axis, so LP2 reaches its largest possible margin. With point
    // contacts rank(G) = 6 already (vertical friction forces give the x/y torques, tangential ones the z torque);
    // soft fingers add the torsional columns, which cannot lower the rank, and their 4-D cones are thinner in
    // the torsion direction (|m_n| <= b_v L f_n, b_v = 0.1), so the soft-finger margin is the smaller axis margin of
    // that cone. Both models report frictional form closure, hence (no hand Jacobian) force closure.
    const auto cs = equator3(0.5);
    const ForceClosureResult p = checkForceClosure(cs, pointOptions());
    EXPECT_EQ(p.rankG, 6);
    EXPECT_TRUE(p.frictionalFormClosure);
    EXPECT_TRUE(p.forceClosure);
    EXPECT_NEAR(p.formClosureMargin, pointAxisMargin(0.5, 8), 1e-9);
    EXPECT_EQ(p.internalForceMargin, 0.0);

    const ForceClosureResult s = checkForceClosure(cs);  // SoftFinger by default
    EXPECT_EQ(s.rankG, 6);
    EXPECT_TRUE(s.frictionalFormClosure);
    EXPECT_TRUE(s.forceClosure);
    EXPECT_NEAR(s.formClosureMargin, softAxisMargin(0.5, 8, 0.1), 1e-9);
}

TEST(ForceClosure, FourTetrahedralContacts)
{
    for (double mu : {0.2, 0.5, 1.0})
    {
        const auto cs = tetrahedral(mu);
        const ForceClosureResult p = checkForceClosure(cs, pointOptions());
        EXPECT_EQ(p.rankG, 6);
        EXPECT_TRUE(p.forceClosure);
        EXPECT_NEAR(p.formClosureMargin, pointAxisMargin(mu, 8), 1e-9);
        const ForceClosureResult s = checkForceClosure(cs);
        EXPECT_TRUE(s.forceClosure);
        EXPECT_NEAR(s.formClosureMargin, softAxisMargin(mu, 8, 0.1), 1e-9);
    }
}

TEST(ForceClosure, AntipodalSoftFingerPair)
{
    // The seed: "force closure grasps require ... only 2 [contacts] for that same 6 DOF object assuming a
    // soft-fingered manipulator". Two antipodal soft contacts: the forces span R^3, p x f spans the torques
    // orthogonal to the contact line and the torsional moments supply the torque about it, so rank(G) = 6; the
    // squeezing force lambda_i = (1, 0, 0, 0) is in equilibrium and strictly inside both 4-D cones, so LP2 gives
    // d* > 0 (again the axis margin). With point contacts the torque about the contact line is missing:
    // rank(G) = 5 and step 1 already rules out force closure.
    const std::vector<Contact> cs = {sphereContact({1, 0, 0}, 0.5), sphereContact({-1, 0, 0}, 0.5)};
    const ForceClosureResult s = checkForceClosure(cs);
    EXPECT_EQ(s.rankG, 6);
    EXPECT_TRUE(s.frictionalFormClosure);
    EXPECT_TRUE(s.forceClosure);
    EXPECT_NEAR(s.formClosureMargin, softAxisMargin(0.5, 8, 0.1), 1e-9);

    const ForceClosureResult p = checkForceClosure(cs, pointOptions());
    EXPECT_EQ(p.rankG, 5);
    EXPECT_FALSE(p.frictionalFormClosure);
    EXPECT_FALSE(p.forceClosure);
    EXPECT_EQ(p.formClosureMargin, 0.0);  // LP2 not run
}

TEST(ForceClosure, NormalsInOneHalfSpace)
{
    for (ContactModel model : {ContactModel::PointWithFriction, ContactModel::SoftFinger})
    {
        ForceClosureOptions o;
        o.model = model;
        const ForceClosureResult r = checkForceClosure(oneSided(0.5), o);
        EXPECT_EQ(r.rankG, 6);  // full rank, but every contact force pushes up: no equilibrium inside the cones
        EXPECT_FALSE(r.frictionalFormClosure);
        EXPECT_FALSE(r.forceClosure);
        EXPECT_LT(r.formClosureMargin, 1e-9);
    }
}

TEST(ForceClosure, FrictionlessContacts)
{
    // mu = 0: the linearised cones have empty interiors, so LP2's d* is 0 for any contact set.
    for (ContactModel model : {ContactModel::PointWithFriction, ContactModel::SoftFinger})
    {
        ForceClosureOptions o;
        o.model = model;
        const ForceClosureResult r = checkForceClosure(equator3(0.0), o);
        EXPECT_FALSE(r.frictionalFormClosure);
        EXPECT_FALSE(r.forceClosure);
        EXPECT_LT(r.formClosureMargin, 1e-9);
    }
}

TEST(ForceClosure, RankDeficientSets)
{
    // collinear point contacts: no torque about the common line, rank 5
    const std::vector<Contact> line = {sphereContact({1, 0, 0}, 0.8), sphereContact({-1, 0, 0}, 0.8),
                                       sphereContact({1, 0, 0}, 0.8, 0.02)};
    ForceClosureResult r = checkForceClosure(line, pointOptions());
    EXPECT_EQ(r.rankG, 5);
    EXPECT_FALSE(r.forceClosure);
    // one soft finger: 4 columns
    r = checkForceClosure({sphereContact({0, 0, 1}, 1.0)});
    EXPECT_EQ(r.rankG, 4);
    EXPECT_FALSE(r.forceClosure);
    // soft fingers all at the torque reference point with two normal directions: torques only from torsion
    std::vector<Contact> atCenter = {sphereContact({1, 0, 0}, 1.0, 0.0), sphereContact({0, 1, 0}, 1.0, 0.0),
                                     sphereContact({-1, 0, 0}, 1.0, 0.0)};
    ForceClosureOptions o;
    o.torqueScale = 0.05;
    r = checkForceClosure(atCenter, o);
    EXPECT_EQ(r.rankG, 5);
    EXPECT_FALSE(r.forceClosure);
    // no contacts
    r = checkForceClosure({});
    EXPECT_EQ(r.rankG, 0);
    EXPECT_FALSE(r.forceClosure);
}

TEST(ForceClosure, ClassificationIndependentOfTorqueScaleForPointContacts)
{
    ompl::RNG rng(3);
    for (int i = 0; i < 40; ++i)
    {
        const auto cs = randomContacts(rng, 3 + i % 3);
        ForceClosureOptions o = pointOptions();
        const bool automatic = checkForceClosure(cs, o).forceClosure;
        o.torqueScale = 1.0;
        EXPECT_EQ(checkForceClosure(cs, o).forceClosure, automatic);
        o.torqueScale = 0.01;
        EXPECT_EQ(checkForceClosure(cs, o).forceClosure, automatic);
    }
}

TEST(ForceClosure, InternalForcesWithHandJacobian)
{
    const auto cs = tetrahedral(0.5);
    for (ContactModel model : {ContactModel::PointWithFriction, ContactModel::SoftFinger})
    {
        ForceClosureOptions o;
        o.model = model;
        const Eigen::MatrixXd g = graspMatrix(cs, Eigen::Vector3d::Zero(), model);
        const Eigen::Index m = g.cols();

        // Fully actuated contacts (J = I): N(J^T) = 0, so N(G) and N(J^T) meet only in 0: LP3 d* = 0, closure.
        const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(m, m);
        o.handJacobian = &identity;
        ForceClosureResult r = checkForceClosure(cs, o);
        EXPECT_TRUE(r.frictionalFormClosure);
        EXPECT_NEAR(r.internalForceMargin, 0.0, 1e-9);
        EXPECT_TRUE(r.forceClosure);

        // J spanning exactly the internal forces N(G): J^T lambda = 0 forces lambda into range(G^T), which meets
        // N(G) only in 0: closure.
        const Eigen::MatrixXd internal = nullSpace(g);
        o.handJacobian = &internal;
        r = checkForceClosure(cs, o);
        EXPECT_NEAR(r.internalForceMargin, 0.0, 1e-9);
        EXPECT_TRUE(r.forceClosure);

        // A hand whose joints only move the contacts like a rigid body (J = G^T): N(J^T) = N(G), so every internal
        // force is uncontrollable; LP3 finds one with all normal components >= d* > 0 (the squeeze), no closure.
        const Eigen::MatrixXd rigid = g.transpose();
        o.handJacobian = &rigid;
        r = checkForceClosure(cs, o);
        EXPECT_TRUE(r.frictionalFormClosure);
        EXPECT_GT(r.internalForceMargin, 0.5);
        EXPECT_FALSE(r.forceClosure);

        // locked joints (J = 0, one column): same conclusion
        const Eigen::MatrixXd locked = Eigen::MatrixXd::Zero(m, 1);
        o.handJacobian = &locked;
        r = checkForceClosure(cs, o);
        EXPECT_GT(r.internalForceMargin, 0.5);
        EXPECT_FALSE(r.forceClosure);
    }
}

TEST(ForceClosure, LpThreeSkippedWithoutFrictionalFormClosure)
{
    ForceClosureOptions o = pointOptions();
    const Eigen::MatrixXd locked = Eigen::MatrixXd::Zero(12, 1);
    o.handJacobian = &locked;
    const ForceClosureResult r = checkForceClosure(oneSided(0.5), o);
    EXPECT_FALSE(r.frictionalFormClosure);
    EXPECT_FALSE(r.forceClosure);
    EXPECT_EQ(r.internalForceMargin, 0.0);
}

TEST(ForceClosure, ClpFailureCarriesContactsAtFullPrecision)
{
    ForceClosureOptions o;
    o.lpIterationLimit = 0;  // Clp stops before the optimum: reported as an error, not as "no closure"
    std::vector<Contact> cs = tetrahedral(0.5);
    cs[0].mu = 0.1;  // printed with 17 significant digits
    try
    {
        checkForceClosure(cs, o);
        ADD_FAILURE() << "expected ompl_grasp::Error";
    }
    catch (const Error &e)
    {
        const std::string what = e.what();
        EXPECT_NE(what.find("Clp did not solve LP2"), std::string::npos) << what;
        EXPECT_NE(what.find("mu 0.10000000000000001"), std::string::npos) << what;
        EXPECT_NE(what.find("[3] position"), std::string::npos) << what;
    }
}

TEST(ForceClosure, PointContactLp2AgreesWithEpsilonSign)
{
    // With point contacts and n_g = K the LP2 pyramid is the cone spanned by the K epsilon cone edges, so frictional
    // form closure (rank 6 and an internal force strictly inside the cones) holds exactly when those edge wrenches
    // positively span R^6, i.e. when the origin is inside their hull (epsilon > 0).
    ompl::RNG rng(12);
    int agree = 0;
    for (int i = 0; i < 150; ++i)
    {
        const auto cs = randomContacts(rng, 3 + i % 4);
        ForceClosureOptions o = pointOptions();
        o.pyramidSides = 4 + i % 5;
        const bool lp = checkForceClosure(cs, o).frictionalFormClosure;
        const bool eps = epsilonQuality(cs, Eigen::Vector3d::Zero(), 0.05, o.pyramidSides) > 0.0;
        EXPECT_EQ(lp, eps) << "set " << i;
        agree += lp == eps ? 1 : 0;
    }
    EXPECT_EQ(agree, 150);
}

TEST(ForceClosure, WorkspaceOverloadMatchesDefault)
{
    GraspQualityWorkspace ws;
    ompl::RNG rng(8);
    for (int i = 0; i < 20; ++i)
    {
        const auto cs = randomContacts(rng, 4);
        const ForceClosureResult a = checkForceClosure(cs);
        const ForceClosureResult b = checkForceClosure(cs, ForceClosureOptions(), ws);
        EXPECT_EQ(a.rankG, b.rankG);
        EXPECT_EQ(a.forceClosure, b.forceClosure);
        EXPECT_EQ(a.formClosureMargin, b.formClosureMargin);
    }
}

// ---------------------------------------------------------------------------------------------------------------
// epsilonQuality

TEST(Epsilon, FastPathMatchesQhullOnRandomSets)
{
    ompl::RNG rng(2024);
    GraspQualityWorkspace ws;
    int closure = 0;
    int noClosure = 0;
    double worst = 0.0;
    const int edges[] = {3, 4, 6, 8};
    for (int i = 0; i < 400; ++i)
    {
        const int count = 2 + i % 5;
        const auto cs = randomContacts(rng, count);
        const Eigen::Vector3d center(rng.uniformReal(-0.01, 0.01), rng.uniformReal(-0.01, 0.01),
                                     rng.uniformReal(-0.01, 0.01));
        const double L = rng.uniformReal(0.03, 0.08);
        const int k = edges[i % 4];
        const double fast = epsilonQuality(cs, center, L, k, ws);
        const double reference = epsilonQualityQhull(cs, center, L, k);
        EXPECT_NEAR(fast, reference, 1e-6) << "set " << i << " with " << count << " contacts, " << k << " edges";
        EXPECT_GE(fast, 0.0);
        worst = std::max(worst, std::abs(fast - reference));
        (reference > 0.0 ? closure : noClosure)++;
    }
    EXPECT_GT(closure, 80);
    EXPECT_GT(noClosure, 100);
    EXPECT_EQ(ws.epsilonFallbackCount(), 0u);  // the comparison really exercised the fast path
    std::ostringstream os;
    os << worst;
    RecordProperty("max_abs_difference", os.str());
}

TEST(Epsilon, ClosedFormOctahedralGrasp)
{
    // Six contacts at +-r e_k (k = x, y, z), normals -s e_k, L = r, c = 0, 4 cone edges along the two other axes
    // (tangent e_{k+1}). Edge wrenches: w = (-s e_k + mu sigma e_l; mu s sigma e_k x e_l), s, sigma = +-1, l != k.
    // Upper bound: u* = (0; 1, 1, 1) / sqrt 3 gives u* . w = +-mu / sqrt 3 for every w, so eps <= h(u*) = mu / sqrt 3.
    // Lower bound: the 8 wrenches with torque along e_z (contacts on x with tangent y, on y with tangent x) live in
    // the 3-D subspace (f_x, f_y, tau_z): A = (-s, mu sigma, mu s sigma), B = (mu sigma, -s, -mu s sigma). Their hull
    // is a square antiprism: squares tau_z = +-mu (offset mu) and 8 triangles, e.g. through (-1, mu, mu),
    // (mu, 1, mu), (-mu, 1, -mu) with normal (-(1 - mu), 1 + mu, 1 - mu) and offset
    // (1 + mu) / sqrt(3 - 2 mu + 3 mu^2) >= mu for mu <= 1 (the difference of squares factors as
    // (1 - mu)(3 mu + 1)(mu^2 + 1) >= 0); so it contains the 3-D ball of radius mu. Likewise for x and y. For a unit
    // u = (a; b), h(u) >= mu |(a_x, a_y, b_z)| and its two cyclic siblings; their squares add to
    // 2|a|^2 + |b|^2 >= 1, so one is >= 1/3 and h(u) >= mu / sqrt 3. Hence eps = mu / sqrt 3 for 0 < mu <= 1.
    for (double mu : {0.1, 0.3, 0.5, 0.8, 1.0})
    {
        const double r = 0.04;
        const auto cs = octahedral(mu, r);
        EXPECT_NEAR(epsilonQuality(cs, Eigen::Vector3d::Zero(), r, 4), mu / std::sqrt(3.0), 1e-9) << "mu " << mu;
        EXPECT_NEAR(epsilonQualityQhull(cs, Eigen::Vector3d::Zero(), r, 4), mu / std::sqrt(3.0), 1e-9);
    }
}

TEST(Epsilon, InvariantUnderRigidMotion)
{
    ompl::RNG rng(77);
    int tested = 0;
    for (int i = 0; i < 60; ++i)
    {
        auto cs = randomContacts(rng, 3 + i % 4);
        for (Contact &c : cs)  // explicit tangents so that the cone edges move with the contacts
            c.tangent = randomUnit(rng).cross(c.normal);
        const Eigen::Vector3d center(0.003, -0.002, 0.001);
        const double eps = epsilonQuality(cs, center, 0.05, 8);
        const Eigen::Matrix3d rot = randomRotation(rng);
        const Eigen::Vector3d trans(rng.uniformReal(-1, 1), rng.uniformReal(-1, 1), rng.uniformReal(-1, 1));
        const auto moved = transformed(cs, rot, trans);
        EXPECT_NEAR(epsilonQuality(moved, rot * center + trans, 0.05, 8), eps, 1e-9);
        // pure translation keeps the automatic frames too
        auto automatic = cs;
        for (Contact &c : automatic)
            c.tangent.setZero();
        EXPECT_NEAR(epsilonQuality(transformed(automatic, Eigen::Matrix3d::Identity(), trans), center + trans, 0.05),
                    epsilonQuality(automatic, center, 0.05), 1e-9);
        tested += eps > 0.0 ? 1 : 0;
    }
    EXPECT_GT(tested, 10);
}

TEST(Epsilon, NondecreasingInFriction)
{
    ompl::RNG rng(99);
    for (int i = 0; i < 30; ++i)
    {
        auto cs = randomContacts(rng, 3 + i % 3);
        double previous = 0.0;
        for (double mu = 0.05; mu <= 1.5; mu += 0.05)
        {
            for (Contact &c : cs)
                c.mu = mu;
            const double eps = epsilonQuality(cs, Eigen::Vector3d::Zero(), 0.05);
            EXPECT_GE(eps, previous - 1e-12) << "set " << i << " mu " << mu;
            previous = eps;
        }
    }
}

TEST(Epsilon, DegenerateSetsAreExactlyZero)
{
    const Eigen::Vector3d c = Eigen::Vector3d::Zero();
    EXPECT_EQ(epsilonQuality({}, c, 0.05), 0.0);
    EXPECT_EQ(epsilonQuality({sphereContact({0, 0, 1}, 0.5)}, c, 0.05), 0.0);
    const std::vector<Contact> pair = {sphereContact({1, 0, 0}, 0.9), sphereContact({-1, 0, 0}, 0.9)};
    EXPECT_EQ(epsilonQuality(pair, c, 0.05), 0.0);  // 2 point contacts: 16 wrenches in a 5-D affine subspace
    EXPECT_EQ(epsilonQualityQhull(pair, c, 0.05), 0.0);
    ompl::RNG rng(4);
    for (int i = 0; i < 20; ++i)
    {
        const auto two = randomContacts(rng, 2);
        EXPECT_EQ(epsilonQuality(two, c, 0.05), 0.0);
        EXPECT_EQ(epsilonQualityQhull(two, c, 0.05), 0.0);
    }
    EXPECT_EQ(epsilonQuality(equator3(0.0), c, 0.05), 0.0);  // frictionless: wrenches span 3 dimensions
}

TEST(Epsilon, NoForceClosureIsZero)
{
    EXPECT_EQ(epsilonQuality(oneSided(0.5), Eigen::Vector3d::Zero(), 0.05), 0.0);
    EXPECT_EQ(epsilonQualityQhull(oneSided(0.5), Eigen::Vector3d::Zero(), 0.05), 0.0);
    EXPECT_GT(epsilonQuality(tetrahedral(0.5), Eigen::Vector3d::Zero(), 0.05), 0.1);
    EXPECT_GT(epsilonQuality(equator3(0.5), Eigen::Vector3d::Zero(), 0.05), 0.1);
}

TEST(Epsilon, ThreadsAndWorkspacesAgree)
{
    ompl::RNG rng(31);
    std::vector<std::vector<Contact>> sets;
    for (int i = 0; i < 50; ++i)
        sets.push_back(randomContacts(rng, 4));
    std::vector<double> expected;
    for (const auto &cs : sets)
        expected.push_back(epsilonQualityQhull(cs, Eigen::Vector3d::Zero(), 0.05));
    std::vector<double> a(sets.size()), b(sets.size());
    std::thread ta([&] {
        for (std::size_t i = 0; i < sets.size(); ++i)
            a[i] = epsilonQuality(sets[i], Eigen::Vector3d::Zero(), 0.05);
    });
    std::thread tb([&] {
        for (std::size_t i = sets.size(); i-- > 0;)
            b[i] = epsilonQuality(sets[i], Eigen::Vector3d::Zero(), 0.05);
    });
    ta.join();
    tb.join();
    for (std::size_t i = 0; i < sets.size(); ++i)
    {
        EXPECT_NEAR(a[i], expected[i], 1e-6);
        EXPECT_EQ(a[i], b[i]);
    }
}

// ---------------------------------------------------------------------------------------------------------------
// haradaQuality

TEST(Harada, PositiveForForceClosureZeroForOneSided)
{
    EXPECT_GT(haradaQuality(tetrahedral(0.5), Eigen::Vector3d::Zero(), 0.05), 0.1);
    EXPECT_GT(haradaQuality(equator3(0.5), Eigen::Vector3d::Zero(), 0.05), 0.1);
    EXPECT_EQ(haradaQuality(oneSided(0.5), Eigen::Vector3d::Zero(), 0.05), 0.0);
    const std::vector<Contact> pair = {sphereContact({1, 0, 0}, 0.5), sphereContact({-1, 0, 0}, 0.5)};
    EXPECT_EQ(haradaQuality(pair, Eigen::Vector3d::Zero(), 0.05), 0.0);  // rank(M) = 5
    EXPECT_EQ(haradaQuality({}, Eigen::Vector3d::Zero(), 0.05), 0.0);
}

TEST(Harada, ClosedFormOctahedralGrasp)
{
    // Octahedral contacts, L = r, c = 0: w_c = sum_i (n_i; p_i x n_i / L) = 0, and per axis k the two contacts give
    // G S^-1 G^T = blockdiag(diag(1 on k, mu^2 else), mu^2 (I - e_k e_k^T)) (the cross terms cancel between s = +-1).
    // Summed: M = 6 blockdiag((1 + 2 mu^2) I, 2 mu^2 I); the origin is the centre, so the largest ball has radius
    // sqrt(lambda_min(M)) = sqrt(12) mu.
    for (double mu : {0.2, 0.5, 1.0})
        EXPECT_NEAR(haradaQuality(octahedral(mu, 0.03), Eigen::Vector3d::Zero(), 0.03), std::sqrt(12.0) * mu, 1e-9);
}

TEST(Harada, BallRadiusIsTheDistanceToTheEllipsoidSurface)
{
    // The reported radius rho is the distance from the origin to the surface {w_c + M^1/2 z : |z| = 1}: sampled
    // surface points are never closer than rho, and the closest sample is within a small margin of it.
    ompl::RNG rng(21);
    for (int i = 0; i < 10; ++i)
    {
        const auto cs = randomContacts(rng, 4);
        const double rho = haradaQuality(cs, Eigen::Vector3d::Zero(), 0.05);
        if (rho <= 0.0)
            continue;
        // rebuild M and w_c independently
        Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Zero();
        Eigen::Matrix<double, 6, 1> wc = Eigen::Matrix<double, 6, 1>::Zero();
        const Eigen::MatrixXd g = graspMatrix(cs, Eigen::Vector3d::Zero(), ContactModel::PointWithFriction, 0.05);
        for (std::size_t k = 0; k < cs.size(); ++k)
        {
            const double mu2 = cs[k].mu * cs[k].mu;
            const Eigen::Vector3d axes(0.5, 0.5 * mu2, 0.5 * mu2);  // squared semi-axes along n, t, o
            const Eigen::Matrix<double, 6, 3> gk = g.middleCols(3 * k, 3);
            m += static_cast<double>(cs.size()) * gk * axes.asDiagonal() * gk.transpose();
            wc += gk.col(0);
        }
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(m);
        const Eigen::Matrix<double, 6, 6> root = eig.operatorSqrt();
        double closest = kInf;
        Eigen::Matrix<double, 6, 1> best;
        for (int s = 0; s < 5000; ++s)
        {
            Eigen::Matrix<double, 6, 1> z;
            for (int j = 0; j < 6; ++j)
                z(j) = rng.gaussian01();
            z.normalize();
            const double d = (wc + root * z).norm();
            EXPECT_GE(d, rho - 1e-9);
            if (d < closest)
            {
                closest = d;
                best = z;
            }
        }
        // polish the best sample by projected gradient descent on |w_c + M^1/2 z|^2 over the unit sphere
        const double step = 0.5 / eig.eigenvalues()(5);
        for (int it = 0; it < 20000; ++it)
            best = (best - step * root * (wc + root * best)).normalized();
        const double polished = (wc + root * best).norm();
        EXPECT_GE(polished, rho - 1e-9);
        EXPECT_NEAR(polished, rho, 1e-6 * (1.0 + rho));
    }
}

TEST(Harada, InvariantUnderRigidMotion)
{
    ompl::RNG rng(55);
    for (int i = 0; i < 30; ++i)
    {
        const auto cs = randomContacts(rng, 3 + i % 3);
        const Eigen::Vector3d center(0.002, 0.001, -0.003);
        const double q = haradaQuality(cs, center, 0.05);
        const Eigen::Matrix3d rot = randomRotation(rng);
        const Eigen::Vector3d trans(rng.uniformReal(-1, 1), rng.uniformReal(-1, 1), rng.uniformReal(-1, 1));
        EXPECT_NEAR(haradaQuality(transformed(cs, rot, trans), rot * center + trans, 0.05), q, 1e-9);
    }
}

// ---------------------------------------------------------------------------------------------------------------
// Bad input

TEST(BadInput, ContactFieldsNameIndexAndField)
{
    const Eigen::Vector3d c = Eigen::Vector3d::Zero();
    auto withBad = [](const std::function<void(Contact &)> &spoil) {
        std::vector<Contact> cs = tetrahedral(0.5);
        spoil(cs[2]);
        return cs;
    };
    struct Case
    {
        const char *name;
        std::function<void(Contact &)> spoil;
        const char *fragment;
    };
    const std::vector<Case> cases = {
        {"NaN position", [](Contact &k) { k.position.y() = kNaN; }, "contacts[2].position"},
        {"infinite position", [](Contact &k) { k.position.x() = kInf; }, "contacts[2].position"},
        {"NaN normal", [](Contact &k) { k.normal.z() = kNaN; }, "contacts[2].normal"},
        {"zero normal", [](Contact &k) { k.normal.setZero(); }, "contacts[2].normal: must be non-zero"},
        {"tiny normal", [](Contact &k) { k.normal = Eigen::Vector3d(1e-8, 0, 0); }, "contacts[2].normal"},
        {"negative mu", [](Contact &k) { k.mu = -0.1; }, "contacts[2].mu"},
        {"NaN mu", [](Contact &k) { k.mu = kNaN; }, "contacts[2].mu"},
        {"infinite mu", [](Contact &k) { k.mu = kInf; }, "contacts[2].mu"},
        {"NaN tangent", [](Contact &k) { k.tangent.x() = kNaN; }, "contacts[2].tangent"},
        {"parallel tangent", [](Contact &k) { k.tangent = 3.0 * k.normal; }, "contacts[2].tangent: must not be"},
    };
    for (const Case &bad : cases)
    {
        SCOPED_TRACE(bad.name);
        const auto cs = withBad(bad.spoil);
        expectError([&] { checkForceClosure(cs); }, std::string("checkForceClosure: ") + bad.fragment);
        expectError([&] { epsilonQuality(cs, c, 0.05); }, std::string("epsilonQuality: ") + bad.fragment);
        expectError([&] { epsilonQualityQhull(cs, c, 0.05); }, std::string("epsilonQualityQhull: ") + bad.fragment);
        expectError([&] { haradaQuality(cs, c, 0.05); }, std::string("haradaQuality: ") + bad.fragment);
        expectError([&] { graspMatrix(cs, c, ContactModel::SoftFinger); }, std::string("graspMatrix: ") + bad.fragment);
    }
    Contact single;
    expectError([&] { contactFrame(single); }, "contactFrame: contact.normal: must be non-zero");
}

TEST(BadInput, ForceClosureOptions)
{
    const auto cs = tetrahedral(0.5);
    struct Case
    {
        std::function<void(ForceClosureOptions &)> spoil;
        const char *fragment;
    };
    const Eigen::MatrixXd wrongRows = Eigen::MatrixXd::Identity(12, 12);  // 12 rows, SoftFinger needs 16
    Eigen::MatrixXd nanJacobian = Eigen::MatrixXd::Identity(16, 16);
    nanJacobian(3, 5) = kNaN;
    const std::vector<Case> cases = {
        {[](ForceClosureOptions &o) { o.pyramidSides = 2; }, "options.pyramidSides: must be >= 3, got 2"},
        {[](ForceClosureOptions &o) { o.torsionalFriction = -0.1; }, "options.torsionalFriction"},
        {[](ForceClosureOptions &o) { o.torsionalFriction = kNaN; }, "options.torsionalFriction"},
        {[](ForceClosureOptions &o) { o.torsionalFriction = 0.0; }, "must be > 0 for ContactModel::SoftFinger"},
        {[](ForceClosureOptions &o) { o.torqueScale = -1.0; }, "options.torqueScale"},
        {[](ForceClosureOptions &o) { o.torqueScale = kInf; }, "options.torqueScale"},
        {[](ForceClosureOptions &o) { o.center.x() = kNaN; }, "options.center"},
        {[](ForceClosureOptions &o) { o.rankTolerance = -1e-9; }, "options.rankTolerance"},
        {[](ForceClosureOptions &o) { o.marginTolerance = kNaN; }, "options.marginTolerance"},
        {[](ForceClosureOptions &o) { o.lpIterationLimit = -1; }, "options.lpIterationLimit"},
        {[&](ForceClosureOptions &o) { o.handJacobian = &wrongRows; },
         "options.handJacobian: expected 16 rows (4 per contact for ContactModel::SoftFinger, 4 contacts), got 12"},
        {[&](ForceClosureOptions &o) { o.handJacobian = &nanJacobian; }, "options.handJacobian(3, 5): must be finite"},
    };
    for (const Case &bad : cases)
    {
        ForceClosureOptions o;
        bad.spoil(o);
        expectError([&] { checkForceClosure(cs, o); }, bad.fragment);
    }
    // torsionalFriction = 0 is fine for point contacts
    ForceClosureOptions o = pointOptions();
    o.torsionalFriction = 0.0;
    EXPECT_TRUE(checkForceClosure(cs, o).forceClosure);
}

TEST(BadInput, QualityArguments)
{
    const auto cs = tetrahedral(0.5);
    const Eigen::Vector3d c = Eigen::Vector3d::Zero();
    const Eigen::Vector3d nanCenter(0, kNaN, 0);
    for (double bad : {0.0, -0.05, kNaN, kInf})
    {
        expectError([&] { epsilonQuality(cs, c, bad); }, "epsilonQuality: torqueScale: must be finite and > 0");
        expectError([&] { epsilonQualityQhull(cs, c, bad); }, "epsilonQualityQhull: torqueScale");
        expectError([&] { haradaQuality(cs, c, bad); }, "haradaQuality: torqueScale");
        expectError([&] { graspMatrix(cs, c, ContactModel::PointWithFriction, bad); }, "graspMatrix: torqueScale");
    }
    for (int bad : {2, 0, -8})
    {
        expectError([&] { epsilonQuality(cs, c, 0.05, bad); }, "epsilonQuality: coneEdges: must be >= 3");
        expectError([&] { epsilonQualityQhull(cs, c, 0.05, bad); }, "epsilonQualityQhull: coneEdges");
    }
    expectError([&] { epsilonQuality(cs, nanCenter, 0.05); }, "epsilonQuality: center: must be finite");
    expectError([&] { epsilonQualityQhull(cs, nanCenter, 0.05); }, "epsilonQualityQhull: center");
    expectError([&] { haradaQuality(cs, nanCenter, 0.05); }, "haradaQuality: center");
    expectError([&] { graspMatrix(cs, nanCenter, ContactModel::SoftFinger); }, "graspMatrix: center");
}

TEST(BadInput, NonUnitNormalsAreNormalised)
{
    auto cs = tetrahedral(0.5);
    const double eps = epsilonQuality(cs, Eigen::Vector3d::Zero(), 0.05);
    const ForceClosureResult fc = checkForceClosure(cs);
    for (Contact &c : cs)
        c.normal *= 7.5;
    EXPECT_NEAR(epsilonQuality(cs, Eigen::Vector3d::Zero(), 0.05), eps, 1e-12);
    EXPECT_NEAR(checkForceClosure(cs).formClosureMargin, fc.formClosureMargin, 1e-12);
}

using ompl_grasp_test::ballPinch;

TEST(SqueezeBalance, BallPinchHoldsAtAndBelowTheEquatorOnly)
{
    const std::vector<char> fingers(3, 1);
    SqueezeBalanceOptions o;
    o.frictionSafetyFactor = 1.25;
    EXPECT_TRUE(squeezeBalance(ballPinch(0.0), fingers, o));
    EXPECT_TRUE(squeezeBalance(ballPinch(-20.0 * M_PI / 180.0), fingers, o));  // the squeeze lifts, friction limits it
    // 35 deg above the equator every finger pushes the ball down with 0.57 f_n, friction holds at most 0.4 f_n
    EXPECT_FALSE(squeezeBalance(ballPinch(35.0 * M_PI / 180.0), fingers, o));
    // passive (palm-like) contacts below the equator cradle the ball; above it they can only push it down
    EXPECT_TRUE(squeezeBalance(ballPinch(-35.0 * M_PI / 180.0), std::vector<char>(3, 0), o));
    EXPECT_FALSE(squeezeBalance(ballPinch(35.0 * M_PI / 180.0), std::vector<char>(3, 0), o));
    // a heavier object is not held at the equator by the bounded squeeze (3 x 2 x 5 N x 0.4 = 12 N < 3 kg x 9.81)
    o.objectMass = 3.0;
    EXPECT_FALSE(squeezeBalance(ballPinch(0.0), fingers, o));
    EXPECT_FALSE(squeezeBalance({}, {}, SqueezeBalanceOptions{}));  // no contacts hold nothing
}

TEST(SqueezeBalance, FrameFollowsUpAndCentre)
{
    // the ball pinched 35 deg below its equator with "up" reversed is the pinch above the equator
    SqueezeBalanceOptions o;
    o.frictionSafetyFactor = 1.25;
    o.up = -Eigen::Vector3d::UnitZ();
    EXPECT_FALSE(squeezeBalance(ballPinch(-35.0 * M_PI / 180.0), std::vector<char>(3, 1), o));
    // translating contacts and centre together changes nothing
    std::vector<Contact> moved = ballPinch(0.0);
    for (Contact &c : moved)
        c.position += Eigen::Vector3d(0.6, -0.2, 0.8);
    SqueezeBalanceOptions m;
    m.center = Eigen::Vector3d(0.6, -0.2, 0.8);
    EXPECT_TRUE(squeezeBalance(moved, std::vector<char>(3, 1), m));
}

TEST(SqueezeBalance, FastPathAgreesWithClp)
{
    // Pinches of 1-4 contacts on a ball or an ellipsoid (random latitudes, so about half are held), random active
    // flags, mu, up, load and squeeze: the fast path (SVD + dense simplex) and the Clp reference decide alike.
    ompl::RNG rng(41);
    int held = 0, dropped = 0, disagree = 0;
    const int sets = 3000;
    for (int n = 0; n < sets; ++n)
    {
        const int count = 1 + n % 4;
        const Eigen::Vector3d radii = rng.uniform01() < 0.5 ? Eigen::Vector3d::Constant(0.04)
                                                            : Eigen::Vector3d(rng.uniformReal(0.03, 0.06),
                                                                              rng.uniformReal(0.03, 0.06),
                                                                              rng.uniformReal(0.03, 0.06));
        const double latitude = rng.uniformReal(-0.8, 0.8);
        std::vector<Contact> cs;
        std::vector<char> active;
        for (int i = 0; i < count; ++i)
        {
            const double a = 2.0 * M_PI * i / count + rng.uniformReal(-0.3, 0.3);
            const double lat = latitude + rng.uniformReal(-0.2, 0.2);
            const Eigen::Vector3d d(std::cos(lat) * std::cos(a), std::cos(lat) * std::sin(a), std::sin(lat));
            Contact c;
            c.position = radii.cwiseProduct(d);
            c.normal = -radii.cwiseInverse().cwiseProduct(radii.cwiseInverse()).cwiseProduct(c.position).normalized();
            c.mu = rng.uniformReal(0.2, 1.0);
            cs.push_back(c);
            active.push_back(rng.uniform01() < 0.8 ? 1 : 0);
        }
        SqueezeBalanceOptions o;
        o.frictionSafetyFactor = rng.uniformReal(1.0, 1.5);
        o.objectMass = rng.uniformReal(0.1, 1.0);
        o.fingerForce = rng.uniformReal(2.0, 10.0);
        o.forceRatio = rng.uniformReal(1.0, 3.0);
        o.acceleration = rng.uniformReal(0.0, 3.0);
        o.up = (Eigen::Vector3d::UnitZ() + 0.3 * randomUnit(rng)).normalized();
        o.center = Eigen::Vector3d(rng.uniformReal(-0.005, 0.005), rng.uniformReal(-0.005, 0.005),
                                   rng.uniformReal(-0.005, 0.005));
        const bool fast = squeezeBalance(cs, active, o);
        const bool reference = squeezeBalanceClp(cs, active, o);
        disagree += fast != reference ? 1 : 0;
        (reference ? held : dropped) += 1;
    }
    EXPECT_EQ(disagree, 0);
    EXPECT_GT(held, sets / 10);
    EXPECT_GT(dropped, sets / 10);
}

TEST(SqueezeBalance, BadInputIsRejected)
{
    const std::vector<Contact> cs = ballPinch(0.0);
    const std::vector<char> act(3, 1);
    auto expectBad = [&](const std::function<void(SqueezeBalanceOptions &)> &edit, const std::string &field) {
        SqueezeBalanceOptions o;
        edit(o);
        EXPECT_ERROR_MATCHES(squeezeBalance(cs, act, o), field);
    };
    const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
    for (double bad : {0.0, -1.0, nan, inf})
        expectBad([bad](SqueezeBalanceOptions &o) { o.objectMass = bad; }, "options.objectMass");
    for (double bad : {0.0, nan})
        expectBad([bad](SqueezeBalanceOptions &o) { o.gravity = bad; }, "options.gravity");
    for (double bad : {-0.1, 9.81, nan})
        expectBad([bad](SqueezeBalanceOptions &o) { o.acceleration = bad; }, "options.acceleration");
    expectBad([](SqueezeBalanceOptions &o) { o.up = Eigen::Vector3d::Zero(); }, "options.up");
    expectBad([nan](SqueezeBalanceOptions &o) { o.center.x() = nan; }, "options.center");
    for (double bad : {0.0, -5.0, inf})
        expectBad([bad](SqueezeBalanceOptions &o) { o.fingerForce = bad; }, "options.fingerForce");
    for (double bad : {0.5, nan})
        expectBad([bad](SqueezeBalanceOptions &o) { o.forceRatio = bad; }, "options.forceRatio");
    for (double bad : {0.9, inf})
        expectBad([bad](SqueezeBalanceOptions &o) { o.frictionSafetyFactor = bad; }, "options.frictionSafetyFactor");
    EXPECT_ERROR_MATCHES(squeezeBalance(cs, std::vector<char>(2, 1), SqueezeBalanceOptions{}),
                         "active has 2 entries for 3 contacts");
    std::vector<Contact> badMu = cs;
    badMu[1].mu = -1.0;
    EXPECT_ERROR_MATCHES(squeezeBalance(badMu, act, SqueezeBalanceOptions{}), "contacts\\[1\\]");
}
