// HST_FLATTEN inlines everything a hot function calls (the model, the
// discretisation, the cost): the compiler's heuristics leave the per-step
// calls out of line, which costs about a third of a prediction. Sanitizer
// builds skip it, where it multiplies compile time for no gain.
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define HST_FLATTEN
#else
#define HST_FLATTEN [[gnu::flatten]]
#endif
