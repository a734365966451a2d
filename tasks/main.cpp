// SPDX-License-Identifier: Apache-2.0
#include "tasks/cli.hpp"

int main(int argc, char** argv) { return swiftlet::tasks::swiftlet_main(argc, argv); }
