// SPDX-License-Identifier: Apache-2.0
// The `swiftlet` command line (DESIGN §5). Exit codes: 0 success, 1 mission failed, 2 bad input.
#pragma once

namespace swiftlet::cli {

int swiftlet_main(int argc, char** argv);

}  // namespace swiftlet::cli
