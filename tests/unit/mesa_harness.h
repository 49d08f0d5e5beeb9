/*
 * mesa_harness.h — Mesa's llvmpipe (through OSMesa, headless) as an independent reference
 * rasteriser for coverage tests. Nobody here wrote it; it is a 1/256-pixel, pixel-centre,
 * top-left rasteriser, which equals the 1/16 rule exactly for vertices on the 1/16 grid,
 * provided (TOOLING-NOTES): scene y maps straight to GL window y, rows are read back without
 * a flip, and no vertex leaves the viewport (GL clipping would move it). So the scene's
 * width x height window is drawn at an offset `margin` inside a larger GL target.
 */
#ifndef FIXEL_TESTS_MESA_HARNESS_H
#define FIXEL_TESTS_MESA_HARNESS_H

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "reference/fxref_scenes.h"

class MesaCoverage {
public:
    // The GL target is (width + 2 margin) x (height + 2 margin); keep it a power of two so
    // that the float maths from window to clip coordinates and back is exact.
    MesaCoverage(int width, int height, int margin) : w_(width), h_(height), m_(margin) {
        gw_ = width + 2 * margin;
        gh_ = height + 2 * margin;
        setenv("GALLIUM_DRIVER", "llvmpipe", 1);  // before the context exists
        ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
        if (!ctx_) return;
        buf_.assign((size_t)gw_ * gh_ * 4, 0);
        if (!OSMesaMakeCurrent(ctx_, buf_.data(), GL_UNSIGNED_BYTE, gw_, gh_)) {
            OSMesaDestroyContext(ctx_);
            ctx_ = nullptr;
            return;
        }
        const char *r = (const char *)glGetString(GL_RENDERER);
        renderer_ = r ? r : "";
        glViewport(0, 0, gw_, gh_);
        glMatrixMode(GL_PROJECTION);
        glLoadIdentity();
        glMatrixMode(GL_MODELVIEW);
        glLoadIdentity();
        glDisable(GL_CULL_FACE);
        glDisable(GL_DITHER);
        glDisable(GL_DEPTH_TEST);
        glShadeModel(GL_FLAT);
        glClearColor(0, 0, 0, 0);
    }
    ~MesaCoverage() {
        if (ctx_) OSMesaDestroyContext(ctx_);
    }
    bool ok() const { return ctx_ != nullptr; }
    const std::string &renderer() const { return renderer_; }

    // Coverage of one triangle (1/16 units) in the width x height window: 1 byte a pixel.
    std::vector<uint8_t> coverage(const fxref::Tri16 &t) {
        glClear(GL_COLOR_BUFFER_BIT);
        glColor4ub(255, 255, 255, 255);
        glBegin(GL_TRIANGLES);
        for (int k = 0; k < 3; ++k) {
            // Window (x, y) -> clip: x_c = 2 x / gw - 1, exact for a power-of-two gw.
            double x = (t.x[k] / 16.0 + m_) * 2.0 / gw_ - 1.0;
            double y = (t.y[k] / 16.0 + m_) * 2.0 / gh_ - 1.0;
            glVertex2d(x, y);
        }
        glEnd();
        glFinish();
        std::vector<uint8_t> out((size_t)w_ * h_);
        for (int y = 0; y < h_; ++y)
            for (int x = 0; x < w_; ++x)
                out[(size_t)y * w_ + x] = buf_[(((size_t)(y + m_) * gw_) + x + m_) * 4] ? 1 : 0;
        return out;
    }
    // Every vertex must stay inside the GL viewport (no GL clipping).
    bool fits(const fxref::Tri16 &t) const {
        for (int k = 0; k < 3; ++k) {
            if (t.x[k] < -m_ * 16 || t.x[k] > (w_ + m_) * 16) return false;
            if (t.y[k] < -m_ * 16 || t.y[k] > (h_ + m_) * 16) return false;
        }
        return true;
    }

private:
    int w_, h_, m_, gw_ = 0, gh_ = 0;
    OSMesaContext ctx_ = nullptr;
    std::vector<uint8_t> buf_;
    std::string renderer_;
};

#endif
