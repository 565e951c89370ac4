// SPDX-License-Identifier: MIT
#pragma once

/// @file
/// The MPI layer: thread ensembles distributed over MPI ranks, with a restartable results
/// file (needs MPI; nldyn.hpp does not include it). Link nldyn::mpi.

#include "nldyn/parallel/integrate_ensemble_mpi.hpp"
#include "nldyn/parallel/mpi_ensemble_options.hpp"
#include "nldyn/parallel/mpi_ensemble_result.hpp"
#include "nldyn/parallel/mpi_environment.hpp"
#include "nldyn/parallel/no_record.hpp"
#include "nldyn/parallel/sweep_entry.hpp"
#include "nldyn/parallel/sweep_file.hpp"
#include "nldyn/parallel/sweep_member.hpp"
