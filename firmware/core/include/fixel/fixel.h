/*
 * fixel.h — the umbrella header: every public fixel header (add new ones here).
 */
#ifndef FIXEL_FIXEL_H
#define FIXEL_FIXEL_H

#include "fixel/fx_math.h"
#include "fixel/fx_vec.h"
#include "fixel/fx_mat.h"
#include "fixel/fx_quat.h"
#include "fixel/fx_render.h"
#include "fixel/fx_context.h"
#include "fixel/fx_pipeline.h"
#include "fixel/fx_texture.h"
#include "fixel/fx_palette.h"

#endif
