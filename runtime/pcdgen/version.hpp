// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The runtime's interface version. Generated headers check it (#error on a mismatch), and the
// generator writes the version it was built with, so the two never disagree silently. Raise it
// whenever what a generated header provides or needs changes.
#define PCDGEN_RUNTIME_VERSION 10
