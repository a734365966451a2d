// SPDX-License-Identifier: Apache-2.0
#include "tasks/cli/cli.hpp"

int main(int argc, char** argv) { return swiftlet::cli::swiftlet_main(argc, argv); }
