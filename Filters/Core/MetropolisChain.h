// The whole sampling core in one include: the chain kernel (ChainKernel.h), the run's
// settings and passes (SamplerPasses.h), the multi-chain Metropolis sampler
// (MetropolisSampler.h), exact independent draws (IndependentSampler.h) and the
// effective sample size (EffectiveSampleSize.h).
#ifndef MetropolisChain_h
#define MetropolisChain_h

#include "ChainKernel.h"
#include "EffectiveSampleSize.h"
#include "IndependentSampler.h"
#include "MetropolisSampler.h"
#include "SamplerPasses.h"

#endif
