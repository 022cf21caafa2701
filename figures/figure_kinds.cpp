// The figure kinds a figure set may name: one row each. A new kind is one file in
// figures/kinds/ that defines NAME_kind(), its declaration here, and its row in the table.
#include "figure_kind.hpp"

namespace repose {

const FigureKind& theta_omega_kind();
const FigureKind& theta_d_kind();
const FigureKind& zeta_r_vs_d_r_kind();
const FigureKind& zeta_d_vs_d_r_kind();
const FigureKind& theta_g_kind();
const FigureKind& theta_wall_friction_kind();
const FigureKind& zeta_r_vs_g_kind();
const FigureKind& zeta_r_vs_omega_kind();
const FigureKind& profiles_kind();
const FigureKind& images_kind();
const FigureKind& tradeoff_kind();

const std::vector<const FigureKind*>& figure_kinds() {
    static const std::vector<const FigureKind*> kinds = {
        &theta_omega_kind(),   &theta_d_kind(),         &zeta_r_vs_d_r_kind(),
        &zeta_d_vs_d_r_kind(), &theta_g_kind(),         &theta_wall_friction_kind(),
        &zeta_r_vs_g_kind(),   &zeta_r_vs_omega_kind(), &profiles_kind(),
        &images_kind(),        &tradeoff_kind(),
    };
    return kinds;
}

const FigureKind* find_figure_kind(const std::string& name) {
    for (const FigureKind* k : figure_kinds())
        if (name == k->name) return k;
    return nullptr;
}

}  // namespace repose
