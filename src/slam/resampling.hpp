// Particle resampling for MRPT's RBPF particles with a cheap map copy. Internal to the slam
// module (it speaks MRPT types); tests/slam/resampling_test.cpp holds it to MRPT's own.
#pragma once

#include <mrpt/bayes/CParticleFilter.h>
#include <mrpt/maps/CMultiMetricMapPDF.h>

namespace activeslam::slam {

// Resamples `pdf` as MRPT 2.5.8's CParticleFilterCapable::performResampling does when called
// by its particle filter: the survivors drawn by computeResampling(`method`) from MRPT's global
// generator, in sorted order, each keeping its log weight (that call resets no weights). MRPT
// copies a particle by serialising its maps and reading them back into a default 40 x 40 m
// grid; here each further copy of a survivor gets a member-by-member copy of its grids.
// Throws std::logic_error for a particle holding a map that is not an occupancy grid.
void resample_particles(mrpt::maps::CMultiMetricMapPDF& pdf,
                        mrpt::bayes::CParticleFilter::TParticleResamplingAlgorithm method);

}  // namespace activeslam::slam
