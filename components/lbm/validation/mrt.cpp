// lbm.mrt: the MRT operator (Lallemand & Luo's energy rates 1.64 / 1.54, flux rate from
// Lambda = 3/16) on the analytical cases the TRT operator is held to: the body-force channel
// (half-way walls, L2 error at 32 across) and the Taylor-Green decay rate (32 and 64 across, and
// its order 32-64), at two relaxation times (the TRT case's 0.8 and 0.6).
#include "validation/cases.hpp"

#include <sstream>

namespace mush::lbm::validation_cases {

mush::validation::Case mrt() {
    return {"lbm.mrt",
            "MRT collision (Lallemand & Luo rates): channel flow and Taylor-Green decay", [] {
                using mush::validation::Metric;
                mush::validation::CaseResult res;
                std::ostringstream os;
                os << "MRT s_e = 1.64, s_eps = 1.54, s_q from Lambda = 3/16;";
                for (double tau : {0.6, 0.8}) {
                    const std::string at = ", tau = " + std::to_string(tau).substr(0, 3);
                    const double l2 = poiseuille_l2_error(32, 3.0 / 16.0, CollisionModel::MRT, tau);
                    const double e16 = taylor_green_decay_error(16, tau, CollisionModel::MRT);
                    const double e32 = taylor_green_decay_error(32, tau, CollisionModel::MRT);
                    const double e64 = taylor_green_decay_error(64, tau, CollisionModel::MRT);
                    res.metrics.push_back(
                        Metric::at_most("channel L2 rel. error, 32 across" + at, l2, 1e-3));
                    res.metrics.push_back(Metric::at_most(
                        "|Taylor-Green decay rate error|, N=32" + at, std::abs(e32), 0.005));
                    res.metrics.push_back(Metric::at_most(
                        "|Taylor-Green decay rate error|, N=64" + at, std::abs(e64), 0.005));
                    res.metrics.push_back(
                        Metric::at_least("Taylor-Green order 32-64" + at,
                                         observed_order(std::abs(e32), std::abs(e64)), 1.9));
                    os << " tau " << tau << ": channel L2 " << l2 << ", decay errors 16/32/64 "
                       << e16 << " / " << e32 << " / " << e64 << ";";
                }
                res.notes.push_back(os.str());
                return res;
            }};
}

} // namespace mush::lbm::validation_cases
