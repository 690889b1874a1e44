// OMPL side of bench/compare-ompl.sh: builds an ompl::geometric::PRM roadmap of N milestones
// with k nearest neighbours on a scene exported by bench/export-scene.py, with analytic
// collision checks equivalent to prm-scene's (point/disc/ball vs boxes, circles, spheres;
// planar arm capsules vs discs and boxes, non-adjacent links against each other).
//
// Usage: prm_ompl SCENE.txt SAMPLES K REPEAT [SEED]
// Prints one JSON object per run on stdout:
//   {"run":r,"build_ms":..,"milestones":..,"edges":..,"state_checks":..,"motion_checks":..}
//
// The roadmap is grown with PRM::growRoadmap(ptc) (sampling + connecting only, like prm's
// Roadmap::build), where ptc stops at SAMPLES milestones; connection is PRM's default
// (each new milestone to its K nearest, GNAT nearest neighbours); motions are checked by
// OMPL's DiscreteMotionValidator at setStateValidityCheckingResolution(resolution /
// maximum extent), i.e. one state every `resolution` of configuration-space distance.
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace ob = ompl::base;
namespace og = ompl::geometric;

struct Box { std::vector<double> lo, hi; };
struct Ball { std::vector<double> c; double r; };

struct Scene {
    bool arm = false;
    int dim = 0;
    double radius = 0.0;       // point robot radius or link radius
    bool self_collision = false;
    double base[2] = {0, 0};
    std::vector<double> links;
    std::vector<std::pair<double, double>> bounds;
    double resolution = 0.01;
    std::vector<Box> boxes;
    std::vector<Ball> balls;
};

static bool load(const char *path, Scene &s) {
    std::ifstream in(path);
    if (!in) return false;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream ls(line);
        std::string tag;
        ls >> tag;
        if (tag == "robot") {
            std::string kind;
            ls >> kind;
            if (kind == "point") {
                ls >> s.dim >> s.radius;
            } else {
                int n, self;
                s.arm = true;
                ls >> n >> s.radius >> self >> s.base[0] >> s.base[1];
                s.self_collision = self != 0;
                s.links.resize(n);
                for (auto &l : s.links) ls >> l;
                s.dim = n;
            }
        } else if (tag == "bounds") {
            double lo, hi;
            ls >> lo >> hi;
            s.bounds.emplace_back(lo, hi);
        } else if (tag == "resolution") {
            ls >> s.resolution;
        } else if (tag == "box") {
            std::vector<double> v;
            double x;
            while (ls >> x) v.push_back(x);
            size_t h = v.size() / 2;
            s.boxes.push_back({std::vector<double>(v.begin(), v.begin() + h), std::vector<double>(v.begin() + h, v.end())});
        } else if (tag == "circle" || tag == "sphere") {
            std::vector<double> v;
            double x;
            while (ls >> x) v.push_back(x);
            double r = v.back();
            v.pop_back();
            s.balls.push_back({v, r});
        }
    }
    return s.dim > 0 && (int)s.bounds.size() == s.dim;
}

// squared distance from point p (n values) to box b
static double point_box2(const double *p, const Box &b, size_t n) {
    double d2 = 0;
    for (size_t i = 0; i < n; ++i) {
        double d = std::max({b.lo[i] - p[i], 0.0, p[i] - b.hi[i]});
        d2 += d * d;
    }
    return d2;
}

// squared distance from point p to segment ab (2-D)
static double point_seg2(const double *p, const double *a, const double *b) {
    double ux = b[0] - a[0], uy = b[1] - a[1];
    double wx = p[0] - a[0], wy = p[1] - a[1];
    double l2 = ux * ux + uy * uy;
    double t = l2 > 0 ? std::clamp((wx * ux + wy * uy) / l2, 0.0, 1.0) : 0.0;
    double dx = wx - t * ux, dy = wy - t * uy;
    return dx * dx + dy * dy;
}

static double cross(double ax, double ay, double bx, double by) { return ax * by - ay * bx; }

static bool seg_seg_intersect(const double *a, const double *b, const double *c, const double *d) {
    double d1 = cross(b[0] - a[0], b[1] - a[1], c[0] - a[0], c[1] - a[1]);
    double d2 = cross(b[0] - a[0], b[1] - a[1], d[0] - a[0], d[1] - a[1]);
    double d3 = cross(d[0] - c[0], d[1] - c[1], a[0] - c[0], a[1] - c[1]);
    double d4 = cross(d[0] - c[0], d[1] - c[1], b[0] - c[0], b[1] - c[1]);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

// squared distance between segments ab and cd (2-D)
static double seg_seg2(const double *a, const double *b, const double *c, const double *d) {
    if (seg_seg_intersect(a, b, c, d)) return 0.0;
    return std::min({point_seg2(a, c, d), point_seg2(b, c, d), point_seg2(c, a, b), point_seg2(d, a, b)});
}

// squared distance between segment ab and a 2-D box
static double seg_box2(const double *a, const double *b, const Box &bx) {
    // inside or crossing: clip the segment against the box (Liang-Barsky)
    double t0 = 0, t1 = 1, dx = b[0] - a[0], dy = b[1] - a[1];
    double p[4] = {-dx, dx, -dy, dy};
    double q[4] = {a[0] - bx.lo[0], bx.hi[0] - a[0], a[1] - bx.lo[1], bx.hi[1] - a[1]};
    bool hit = true;
    for (int i = 0; i < 4 && hit; ++i) {
        if (p[i] == 0) {
            if (q[i] < 0) hit = false;
        } else {
            double t = q[i] / p[i];
            if (p[i] < 0) t0 = std::max(t0, t); else t1 = std::min(t1, t);
            if (t0 > t1) hit = false;
        }
    }
    if (hit) return 0.0;
    double c[4][2] = {{bx.lo[0], bx.lo[1]}, {bx.hi[0], bx.lo[1]}, {bx.hi[0], bx.hi[1]}, {bx.lo[0], bx.hi[1]}};
    double best = std::min(point_box2(a, bx, 2), point_box2(b, bx, 2));
    for (auto &k : c) best = std::min(best, point_seg2(k, a, b));
    return best;
}

struct Checker : public ob::StateValidityChecker {
    const Scene &s;
    mutable std::atomic<unsigned long> checks{0};
    Checker(const ob::SpaceInformationPtr &si, const Scene &sc) : ob::StateValidityChecker(si), s(sc) {}

    bool isValid(const ob::State *state) const override {
        checks.fetch_add(1, std::memory_order_relaxed);
        const double *q = state->as<ob::RealVectorStateSpace::StateType>()->values;
        if (!s.arm) {
            double r2 = s.radius * s.radius;
            for (auto &b : s.boxes)
                if (point_box2(q, b, s.dim) <= r2 && !(s.radius == 0 && point_box2(q, b, s.dim) > 0)) return false;
            for (auto &b : s.balls) {
                double d2 = 0;
                for (int i = 0; i < s.dim; ++i) d2 += (q[i] - b.c[i]) * (q[i] - b.c[i]);
                double rr = b.r + s.radius;
                if (d2 <= rr * rr) return false;
            }
            return true;
        }
        // planar arm: forward kinematics, joints j[0..=n]
        int n = s.dim;
        double j[64][2];
        j[0][0] = s.base[0];
        j[0][1] = s.base[1];
        double th = 0;
        for (int i = 0; i < n; ++i) {
            th += q[i];
            j[i + 1][0] = j[i][0] + s.links[i] * std::cos(th);
            j[i + 1][1] = j[i][1] + s.links[i] * std::sin(th);
        }
        for (int i = 0; i < n; ++i) {
            for (auto &b : s.balls) {
                double rr = b.r + s.radius;
                if (point_seg2(b.c.data(), j[i], j[i + 1]) <= rr * rr) return false;
            }
            for (auto &b : s.boxes)
                if (seg_box2(j[i], j[i + 1], b) <= s.radius * s.radius) return false;
        }
        if (s.self_collision) {
            double d = 2 * s.radius;
            for (int a = 0; a < n; ++a)
                for (int b = a + 2; b < n; ++b)
                    if (seg_seg2(j[a], j[a + 1], j[b], j[b + 1]) <= d * d) return false;
        }
        return true;
    }
};

int main(int argc, char **argv) {
    if (argc < 5) {
        std::fprintf(stderr, "usage: %s SCENE.txt SAMPLES K REPEAT [SEED]\n", argv[0]);
        return 2;
    }
    Scene scene;
    if (!load(argv[1], scene)) {
        std::fprintf(stderr, "cannot read scene %s\n", argv[1]);
        return 2;
    }
    unsigned long samples = std::stoul(argv[2]);
    unsigned int k = std::stoul(argv[3]);
    int repeat = std::stoi(argv[4]);
    unsigned long seed = argc > 5 ? std::stoul(argv[5]) : 1;
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(seed);
    for (int r = 0; r < repeat; ++r) {
        auto space = std::make_shared<ob::RealVectorStateSpace>(scene.dim);
        ob::RealVectorBounds bounds(scene.dim);
        for (int i = 0; i < scene.dim; ++i) {
            bounds.setLow(i, scene.bounds[i].first);
            bounds.setHigh(i, scene.bounds[i].second);
        }
        space->setBounds(bounds);
        auto si = std::make_shared<ob::SpaceInformation>(space);
        auto checker = std::make_shared<Checker>(si, scene);
        si->setStateValidityChecker(checker);
        si->setStateValidityCheckingResolution(scene.resolution / space->getMaximumExtent());
        si->setup();
        auto pdef = std::make_shared<ob::ProblemDefinition>(si);
        og::PRM planner(si);
        planner.setMaxNearestNeighbors(k);
        planner.setProblemDefinition(pdef);
        planner.setup();
        auto before = si->getMotionValidator()->getValidMotionCount() + si->getMotionValidator()->getInvalidMotionCount();
        ob::PlannerTerminationCondition ptc([&] { return planner.milestoneCount() >= samples; });
        auto t0 = std::chrono::steady_clock::now();
        planner.growRoadmap(ptc);
        auto t1 = std::chrono::steady_clock::now();
        auto motions = si->getMotionValidator()->getValidMotionCount() + si->getMotionValidator()->getInvalidMotionCount() - before;
        double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
        std::printf("{\"run\":%d,\"build_ms\":%.3f,\"milestones\":%lu,\"edges\":%lu,\"state_checks\":%lu,\"motion_checks\":%lu}\n",
                    r, ms, planner.milestoneCount(), planner.edgeCount(), checker->checks.load(), (unsigned long)motions);
        std::fflush(stdout);
    }
    return 0;
}
