// bccvol kernels [--json]: the registry, with the columns of the paper's Table 1.
#include "commands.h"
#include <bccvol/util/json.h>

#include <bccvol/kernels/kernel.h>

#include <cstdio>
#include <memory>

namespace bcc::cli {

void add_kernels(CLI::App& app) {
    auto json = std::make_shared<bool>(false);
    auto* s = app.add_subcommand("kernels", "list the reconstruction kernels (the registry)");
    s->add_flag("--json", *json, "one JSON object per kernel and line, every registry field (the scripts read this)");
    s->callback([json] {
        if (*json) {
            for (const Kernel& k : kernels()) {
                JsonObject o;
                o.add("name", k.name).add("lattice", to_string(k.lattice)).add("family", to_string(k.family));
                o.add("description", k.description).add("support", k.support_radius).add("degree", k.degree);
                o.add("continuity", k.continuity).add("interpolating", k.interpolating).add("points", k.points);
                o.add("fetch_nn", k.fetch_nn).add("fetch_lin", k.fetch_lin).add("knots", knots_string(k.knots));
                o.add("default_epsilon", k.default_epsilon).add("mirror_boundary", k.mirror_boundary);
                o.add("prefilter_precision", to_string(k.prefilter_precision)).add("quasi_filters", k.quasi_filters);
                o.add("alternating", to_string(k.alternating)).add("cc_counterpart", k.cc_counterpart);
                o.add("glsl", k.glsl);
                std::printf("%s\n", o.str().c_str());
            }
            return;
        }
        std::printf("%-14s %-4s %-7s %-6s %-5s %-13s %-6s %-6s %-6s %s\n", "kernel", "lat", "support", "degree",
                    "C^k", "interpolates", "points", "NN", "LIN", "description");
        for (const Kernel& k : kernels()) {
            const std::string interp = k.interpolating ? "yes" : std::string("prefilter");
            const std::string cont = k.continuity < 0 ? "-" : "C" + std::to_string(k.continuity);
            const std::string lin = k.fetch_lin ? std::to_string(k.fetch_lin) : "n.a.";
            std::printf("%-14s %-4s %-7g %-6d %-5s %-13s %-6d %-6d %-6s %s\n", k.name, to_string(k.lattice),
                        k.support_radius, k.degree, cont.c_str(), interp.c_str(), k.points, k.fetch_nn, lin.c_str(),
                        k.description);
        }
        std::printf("support: L-inf half-width in lattice units (CC index, BCC doubled grid); NN/LIN: texture\n"
                    "fetches per sample (paper Table 1; LIN = hardware trilinear, n.a. where none applies)\n");
    });
}

}  // namespace bcc::cli
