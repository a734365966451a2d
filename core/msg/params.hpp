// SPDX-License-Identifier: Apache-2.0
// The Params protocol: every parameter struct describes its fields once, in a member template
//
//   template <class V> void visit(V& v) {
//     v.num("alpha_s", alpha_s, 1e-4, 1.0, "motor time constant alpha of (E.5), s");
//     v.flag("enabled", enabled, "...");          // bool
//     v.text("name", name, "...");                // std::string (start-up only structs)
//     v.section("lqr", lqr);                      // nested Params
//   }
//
// num() accepts double, int, Eigen fixed-size vectors and std::array<double, N> (each element is
// range-checked). The YAML loader (core/param_loader) is one visitor; the printer that writes
// the parameters into the log header is another. Pipelines include nothing for this: the
// protocol is duck-typed, so pipelines stay free of core dependencies beyond core/msg.
#pragma once
