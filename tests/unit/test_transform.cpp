// test_transform.cpp — fixel's matrices, seed section 3 transforms and quaternions
// against GLM in double precision, on seeded random inputs. References are computed from
// the very same fx32 inputs (converted exactly to double), so the error measured is the
// fixed-point implementation's own; each bound is the one stated in fx_mat.h / fx_quat.h.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "math_check.h"

using namespace mc;

namespace {

constexpr int kN = 3000;

glm::dmat4 G(const fx_mat4 &m)
{
    glm::dmat4 r;
    for (int c = 0; c < 4; c++)
        for (int k = 0; k < 4; k++) r[c][k] = m.m[c * 4 + k] / kOne;   // both column-major
    return r;
}
glm::dvec3 G(fx_vec3 v) { return glm::dvec3(v.x, v.y, v.z) / kOne; }
glm::dvec4 G(fx_vec4 v) { return glm::dvec4(v.x, v.y, v.z, v.w) / kOne; }
glm::dquat G(fx_quat q) { return glm::dquat(q.w / kOne, q.x / kOne, q.y / kOne, q.z / kOne); }

// Largest element error in LSB between an fx matrix and a double one.
double mat_err(const fx_mat4 &m, const glm::dmat4 &ref)
{
    double e = 0;
    for (int c = 0; c < 4; c++)
        for (int r = 0; r < 4; r++) {
            double x = ref[c][r] * kOne;
            x = x > INT32_MAX ? INT32_MAX : (x < INT32_MIN ? INT32_MIN : x);
            e = std::max(e, std::fabs(m.m[c * 4 + r] - x));
        }
    return e;
}
double vec_err(fx_vec3 v, glm::dvec3 ref)
{
    return std::max({std::fabs(v.x - ref.x * kOne), std::fabs(v.y - ref.y * kOne), std::fabs(v.z - ref.z * kOne)});
}
double quat_err(fx_quat q, glm::dquat r)
{
    return std::max({std::fabs(q.x - r.x * kOne), std::fabs(q.y - r.y * kOne), std::fabs(q.z - r.z * kOne),
                     std::fabs(q.w - r.w * kOne)});
}
bool mat_eq(const fx_mat4 &a, const fx_mat4 &b) { return std::equal(a.m, a.m + 16, b.m); }

fx_vec3 rand_dir(Gen &g) { return fx_vec3_make(g.fx(-1, 1), g.fx(-1, 1), g.fx(-1, 1)); }
fx_vec3 rand_pos(Gen &g, double r) { return fx_vec3_make(g.fx(-r, r), g.fx(-r, r), g.fx(-r, r)); }

fx_mat4 rand_mat(Gen &g, double r)
{
    fx_mat4 m;
    for (fx32 &e : m.m) e = g.fx(-r, r);
    return m;
}

// A random affine model matrix: T * R * S with scales in [0.25, 4] and |t| <= 100.
fx_mat4 rand_affine(Gen &g)
{
    fx_mat4 t, r, s, m;
    fx_mat4_translate(&t, g.fx(-100, 100), g.fx(-100, 100), g.fx(-100, 100));
    fx_mat4_rotate(&r, g.fx(-7, 7), rand_dir(g));
    fx_mat4_scale(&s, g.fx(0.25, 4), g.fx(0.25, 4), g.fx(0.25, 4));
    fx_mat4_mul(&m, &r, &s);
    fx_mat4_mul(&m, &t, &m);
    return m;
}

TEST(FxMat, MulMulVecTransposeAgainstGlm)
{
    Gen g(11);
    ErrorTracker em("fx_mat4_mul", 0.5), ev("fx_mat4_mul_vec4", 0.5), ep("fx_mat4_mul_point3/dir3", 0.5);
    for (int i = 0; i < kN; i++) {
        double r = (i & 1) ? 8 : 1000;
        fx_mat4 a = rand_mat(g, r), b = rand_mat(g, r), o;
        fx_mat4_mul(&o, &a, &b);
        // long double reference for exactness at large magnitudes
        for (int c = 0; c < 4; c++)
            for (int k = 0; k < 4; k++) {
                long double s = 0;
                for (int j = 0; j < 4; j++) s += (long double)a.m[j * 4 + k] * b.m[c * 4 + j];
                em.check(o.m[c * 4 + k], s / 65536.0L, "mul");
            }
        EXPECT_LE(mat_err(o, G(a) * G(b)), 0.5 + 1e-3);   // and GLM agrees
        fx_vec4 v = fx_vec4_make(g.fx(-r, r), g.fx(-r, r), g.fx(-r, r), g.fx(-r, r));
        fx_vec4 mv = fx_mat4_mul_vec4(&a, v);
        glm::dvec4 gv = G(a) * G(v) * kOne;
        ev.check(mv.x, gv.x, "mv"); ev.check(mv.y, gv.y, "mv"); ev.check(mv.z, gv.z, "mv"); ev.check(mv.w, gv.w, "mv");
        fx_vec4 mf = fx_mat4_mul_vec4_fast(&a, v);   // in range here: the same bits
        if (std::fabs(gv.x) < 2e9 && std::fabs(gv.y) < 2e9 && std::fabs(gv.z) < 2e9 && std::fabs(gv.w) < 2e9) {
            EXPECT_EQ(mf.x, mv.x); EXPECT_EQ(mf.y, mv.y); EXPECT_EQ(mf.z, mv.z); EXPECT_EQ(mf.w, mv.w);
        }
        fx_mat4 any;   // whole-range operands: must not trip the sanitizers, and agree when in range
        for (fx32 &e : any.m) e = g.any();
        fx_vec4 va = fx_vec4_make(g.any(), g.any(), g.any(), g.any());
        fx_vec4 sa = fx_mat4_mul_vec4(&any, va), fa = fx_mat4_mul_vec4_fast(&any, va);
        if (sa.x != FX32_MAX && sa.x != FX32_MIN) {
            EXPECT_EQ(fa.x, sa.x);
        }
        fx_vec3 p3 = fx_mat4_mul_point3(&a, fx_vec3_from_vec4(v));
        glm::dvec4 gp = G(a) * glm::dvec4(G(fx_vec3_from_vec4(v)), 1.0) * kOne;
        ep.check(p3.x, gp.x, "p3"); ep.check(p3.y, gp.y, "p3"); ep.check(p3.z, gp.z, "p3");
        fx_vec3 d3 = fx_mat4_mul_dir3(&a, fx_vec3_from_vec4(v));
        glm::dvec4 gd = G(a) * glm::dvec4(G(fx_vec3_from_vec4(v)), 0.0) * kOne;
        ep.check(d3.x, gd.x, "d3"); ep.check(d3.y, gd.y, "d3"); ep.check(d3.z, gd.z, "d3");
        // aliasing: out == a, out == b
        fx_mat4 x = a;
        fx_mat4_mul(&x, &x, &b);
        EXPECT_TRUE(mat_eq(x, o));
        x = b;
        fx_mat4_mul(&x, &a, &x);
        EXPECT_TRUE(mat_eq(x, o));
        fx_mat4 t;
        fx_mat4_transpose(&t, &a);
        EXPECT_EQ(mat_err(t, glm::transpose(G(a))), 0.0);
        fx_mat4_transpose(&t, &t);
        EXPECT_TRUE(mat_eq(t, a));
    }
    fx_mat4 id, big;
    fx_mat4_identity(&id);
    EXPECT_EQ(mat_err(id, glm::dmat4(1.0)), 0.0);
    for (fx32 &e : big.m) e = FX32_MAX;
    fx_mat4_mul(&big, &big, &big);   // saturates instead of wrapping
    EXPECT_EQ(big.m[5], FX32_MAX);
}

TEST(FxMat, ScaleTranslateRotateAgainstGlm)
{
    Gen g(12);
    ErrorTracker eb("fx_mat4_scale/translate", 0.0), ex("fx_mat4_rotate_x/y/z", 0.51),
        ea("fx_mat4_rotate(axis)", 0.6);
    const glm::dvec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
    for (int i = 0; i < kN; i++) {
        fx32 x = g.fx(-300, 300), y = g.fx(-300, 300), z = g.fx(-300, 300);
        fx_mat4 m;
        fx_mat4_scale(&m, x, y, z);
        eb.check_err(mat_err(m, glm::scale(glm::dmat4(1), glm::dvec3(D(x), D(y), D(z)))), "scale");
        fx_mat4_translate(&m, x, y, z);
        eb.check_err(mat_err(m, glm::translate(glm::dmat4(1), glm::dvec3(D(x), D(y), D(z)))), "translate");
        fx32 a = (i % 4 == 0) ? g.any() : g.fx(-10, 10);
        std::string w = "angle " + str(a);
        fx_mat4_rotate_x(&m, a);
        ex.check_err(mat_err(m, glm::rotate(glm::dmat4(1), D(a), X)), w);
        fx_mat4_rotate_y(&m, a);
        ex.check_err(mat_err(m, glm::rotate(glm::dmat4(1), D(a), Y)), w);
        fx_mat4_rotate_z(&m, a);
        ex.check_err(mat_err(m, glm::rotate(glm::dmat4(1), D(a), Z)), w);
        fx_vec3 axis = (i & 1) ? rand_dir(g) : rand_pos(g, 500);
        if (G(axis) == glm::dvec3(0)) continue;
        fx_mat4_rotate(&m, a, axis);
        ea.check_err(mat_err(m, glm::rotate(glm::dmat4(1), D(a), G(axis))), w);
    }
    // A positive angle turns counter-clockwise: x toward y about z, y toward z about x.
    fx_mat4 m;
    fx_mat4_rotate_z(&m, FX_HALF_PI);
    fx_vec4 v = fx_mat4_mul_vec4(&m, fx_vec4_make(FX_ONE, 0, 0, 0));
    EXPECT_NEAR(v.y, FX_ONE, 1);
    fx_mat4_rotate(&m, FX_HALF_PI, fx_vec3_make(0, 0, 0));   // zero axis: identity
    fx_mat4 id;
    fx_mat4_identity(&id);
    EXPECT_TRUE(mat_eq(m, id));
}

TEST(FxMat, ProjectionsAgainstGlm)
{
    Gen g(13);
    ErrorTracker ef("fx_mat4_frustum", 0.5), eo("fx_mat4_ortho", 0.5), ep("fx_mat4_perspective", 0.6);
    for (int i = 0; i < kN; i++) {
        fx32 l = g.fx(-50, 10), r = fx_add(l, g.fx(0.1, 60)), b = g.fx(-50, 10), t = fx_add(b, g.fx(0.1, 60));
        fx32 n = g.fx(0.01, 10), f = fx_add(n, g.fx(0.5, 1000));
        std::string w = "l r b t n f " + str(l, r) + " " + str(b, t) + " " + str(n, f);
        fx_mat4 m;
        fx_mat4_frustum(&m, l, r, b, t, n, f);
        ef.check_err(mat_err(m, glm::frustum(D(l), D(r), D(b), D(t), D(n), D(f))), w);
        fx32 on = g.fx(-100, 100), of = fx_add(on, g.fx(0.1, 200));
        fx_mat4_ortho(&m, l, r, b, t, on, of);
        eo.check_err(mat_err(m, glm::ortho(D(l), D(r), D(b), D(t), D(on), D(of))), w);
        fx32 fov = g.fx(0.1, 3.0), aspect = g.fx(0.25, 4);
        fx_mat4_perspective(&m, fov, aspect, n, f);
        ep.check_err(mat_err(m, glm::perspective(D(fov), D(aspect), D(n), D(f))), w + " fov " + str(fov));
    }
}

TEST(FxMat, SeedConventionsRelateToGl)
{
    Gen g(14);
    for (int i = 0; i < kN; i++) {
        fx32 a = g.fx(-10, 10);
        fx_mat4 seed, gl, glt, glneg;
        double c = std::cos(D(a)), s = std::sin(D(a));
        // The seed's printed x rotation (rows: 1 0 0 / 0 c s / 0 -s c): the transpose of GL's.
        fx_mat4_rotate_x_seed(&seed, a);
        fx_mat4_rotate_x(&gl, a);
        fx_mat4_transpose(&glt, &gl);
        EXPECT_TRUE(mat_eq(seed, glt));
        fx_mat4_rotate_x(&glneg, -a);
        EXPECT_LE(mat_err(seed, G(glneg)), 1.0);   // == GL rotation by -angle (sin is odd to 1 LSB)
        glm::dmat4 printed(1.0);                   // the seed's matrix typed in row by row
        printed[1][1] = c; printed[2][1] = s; printed[1][2] = -s; printed[2][2] = c;
        EXPECT_LE(mat_err(seed, printed), 0.51);
        // z: rows c s 0 / -s c 0, the transpose of GL's
        fx_mat4_rotate_z_seed(&seed, a);
        fx_mat4_rotate_z(&gl, a);
        fx_mat4_transpose(&glt, &gl);
        EXPECT_TRUE(mat_eq(seed, glt));
        printed = glm::dmat4(1.0);
        printed[0][0] = c; printed[1][0] = s; printed[0][1] = -s; printed[1][1] = c;
        EXPECT_LE(mat_err(seed, printed), 0.51);
        // y: the seed's form (rows c 0 s / 0 1 0 / -s 0 c) IS GL's.
        fx_mat4_rotate_y_seed(&seed, a);
        fx_mat4_rotate_y(&gl, a);
        EXPECT_TRUE(mat_eq(seed, gl));
        printed = glm::dmat4(1.0);
        printed[0][0] = c; printed[2][0] = s; printed[0][2] = -s; printed[2][2] = c;
        EXPECT_LE(mat_err(seed, printed), 0.51);

        // Orthographic: seed z row is +2/(f-n); seed(n, f) == GL(-n, -f) == GL(n, f) * scale(1,1,-1).
        fx32 l = g.fx(-50, 0), r = g.fx(1, 50), b = g.fx(-50, 0), t = g.fx(1, 50);
        fx32 n = g.fx(-100, 100), f = fx_add(n, g.fx(0.1, 200));
        fx_mat4_ortho_seed(&seed, l, r, b, t, n, f);
        fx_mat4_ortho(&gl, l, r, b, t, -n, -f);
        EXPECT_TRUE(mat_eq(seed, gl));
        fx_mat4 flip, glflip;
        fx_mat4_ortho(&gl, l, r, b, t, n, f);
        fx_mat4_scale(&flip, FX_ONE, FX_ONE, -FX_ONE);
        fx_mat4_mul(&glflip, &gl, &flip);
        EXPECT_TRUE(mat_eq(seed, glflip));
        printed = glm::dmat4(1.0);   // the seed's ortho typed in
        printed[0][0] = 2 / (D(r) - D(l)); printed[3][0] = -(D(r) + D(l)) / (D(r) - D(l));
        printed[1][1] = 2 / (D(t) - D(b)); printed[3][1] = -(D(t) + D(b)) / (D(t) - D(b));
        printed[2][2] = 2 / (D(f) - D(n)); printed[3][2] = -(D(f) + D(n)) / (D(f) - D(n));
        EXPECT_LE(mat_err(seed, printed), 0.5 + 1e-6);
    }
    // Sense of rotation: GL turns x toward +y about z, the seed's form toward -y.
    fx_mat4 m;
    fx_mat4_rotate_z_seed(&m, FX_HALF_PI);
    fx_vec4 v = fx_mat4_mul_vec4(&m, fx_vec4_make(FX_ONE, 0, 0, 0));
    EXPECT_NEAR(v.y, -FX_ONE, 1);
    // Seed perspective (f = 1/tan(fov/2), typed in) == fx_mat4_perspective (gluPerspective).
    fx32 fov = FX_Q(11, 10), aspect = FX_Q(4, 3), n = FX_Q(1, 10), f = FX_INT(50);
    fx_mat4_perspective(&m, fov, aspect, n, f);
    double ff = 1 / std::tan(D(fov) / 2);
    glm::dmat4 printed(0.0);
    printed[0][0] = ff / D(aspect);
    printed[1][1] = ff;
    printed[2][2] = (D(n) + D(f)) / (D(n) - D(f));
    printed[3][2] = 2 * D(n) * D(f) / (D(n) - D(f));
    printed[2][3] = -1;
    EXPECT_LE(mat_err(m, printed), 1.0);
}

TEST(FxMat, LookAtObjectMvpAgainstGlm)
{
    Gen g(15);
    ErrorTracker el("fx_mat4_look_at", 0.6), eo("fx_mat4_object/basis", 0.0), em("fx_mat4_mvp", 1.0);
    int skipped = 0;
    for (int i = 0; i < kN; i++) {
        fx_vec3 eye = rand_pos(g, 100), center = rand_pos(g, 100), up = rand_dir(g);
        glm::dvec3 ge = G(eye), gc = G(center), gu = G(up);
        // keep to well-posed cameras: up not within ~0.8 degrees of the view direction
        if (glm::length(gc - ge) < 0.01 || glm::length(gu) < 0.1 ||
            std::fabs(glm::dot(glm::normalize(gc - ge), glm::normalize(gu))) > 0.9999) {
            skipped++;
            continue;
        }
        fx_mat4 v;
        fx_mat4_look_at(&v, eye, center, up);
        glm::dmat4 gv = glm::lookAt(ge, gc, gu);
        el.check_err(mat_err(v, gv), "eye " + std::to_string(ge.x));

        fx_vec3 l = rand_dir(g), u = rand_dir(g), f = rand_dir(g), p = rand_pos(g, 100);
        fx_mat4 o, ob;
        fx_mat4_object(&o, l, u, f, p);
        glm::dmat4 go(1.0);   // rows are left, up, facing; column 3 is the position
        for (int k = 0; k < 3; k++) {
            go[k][0] = G(l)[k];
            go[k][1] = G(u)[k];
            go[k][2] = G(f)[k];
        }
        go[3] = glm::dvec4(G(p), 1.0);
        eo.check_err(mat_err(o, go), "object");
        fx_mat4_basis(&ob, l, u, f, p);
        glm::dmat4 gb(glm::dvec4(G(l), 0), glm::dvec4(G(u), 0), glm::dvec4(G(f), 0), glm::dvec4(G(p), 1));
        eo.check_err(mat_err(ob, gb), "basis");

        fx_mat4 proj, model = rand_affine(g), mvp;
        fx_mat4_perspective(&proj, g.fx(0.3, 2.5), g.fx(0.5, 2), g.fx(0.05, 1), g.fx(10, 500));
        fx_mat4_mvp(&mvp, &proj, &v, &model);
        glm::dmat4 ref = G(proj) * G(v) * G(model);
        // two roundings: 0.5 for P*(VM) plus P's row sums times the 0.5 of V*M
        double rows = 0;
        for (int r = 0; r < 4; r++)
            rows = std::max(rows, std::fabs(G(proj)[0][r]) + std::fabs(G(proj)[1][r]) + std::fabs(G(proj)[2][r]) +
                                      std::fabs(G(proj)[3][r]));
        em.check_err(mat_err(mvp, ref) / (0.5 + 0.5 * rows), "mvp (in units of the 2-rounding bound)");
    }
    EXPECT_LT(skipped, kN / 10);
    // The camera maps the eye to the origin and the centre onto -z.
    fx_mat4 v;
    fx_mat4_look_at(&v, fx_vec3_make(FX_INT(3), FX_INT(4), FX_INT(5)), fx_vec3_make(0, 0, 0),
                    fx_vec3_make(0, FX_ONE, 0));
    fx_vec3 e = fx_mat4_mul_point3(&v, fx_vec3_make(FX_INT(3), FX_INT(4), FX_INT(5)));
    fx_vec3 c = fx_mat4_mul_point3(&v, fx_vec3_make(0, 0, 0));
    // each element is within 0.6 LSB, so a point moves by at most 0.6 * (3 + 4 + 5) + 0.5
    EXPECT_LE(std::max({std::abs(e.x), std::abs(e.y), std::abs(e.z)}), 8);
    EXPECT_NEAR(c.z, -F(std::sqrt(50.0)), 4);
    EXPECT_LE(std::abs(c.x) + std::abs(c.y), 4);
}

TEST(FxMat, PerspectiveDivideAndViewport)
{
    Gen g(16);
    ErrorTracker ed("fx_perspective_divide", 0.5), ev("fx_viewport_apply", 0.5);
    for (int i = 0; i < kN * 10; i++) {
        fx_vec4 clip = fx_vec4_make(g.fx(-50, 50), g.fx(-50, 50), g.fx(-50, 50), g.fx(0.01, 50));
        fx_vec3 ndc = fx_perspective_divide(clip);
        glm::dvec4 c = G(clip);
        glm::dvec3 ref = glm::dvec3(c) / c.w * kOne;
        ed.check(ndc.x, ref.x, "div"); ed.check(ndc.y, ref.y, "div"); ed.check(ndc.z, ref.z, "div");
        fx_viewport vp = {(int32_t)(g.bits() % 200) - 50, (int32_t)(g.bits() % 200) - 50,
                          (int32_t)(g.bits() % 2000) + 1, (int32_t)(g.bits() % 2000) + 1};
        fx_vec3 n = fx_vec3_make(g.fx(-2, 2), g.fx(-2, 2), g.fx(-1, 1));
        fx_vec3 w = fx_viewport_apply(&vp, n);
        // GL's glViewport transform with rows counted from the top
        glm::dvec3 gn = G(n);
        ev.check(w.x, (vp.x + (gn.x + 1) * vp.width / 2) * kOne, "vp");
        ev.check(w.y, (vp.y + (1 - gn.y) * vp.height / 2) * kOne, "vp");
        ev.check(w.z, (gn.z + 1) / 2 * kOne, "vp");
    }
    fx_viewport vp = {10, 20, 240, 135};
    fx_vec3 tl = fx_viewport_apply(&vp, fx_vec3_make(-FX_ONE, FX_ONE, -FX_ONE));
    fx_vec3 br = fx_viewport_apply(&vp, fx_vec3_make(FX_ONE, -FX_ONE, FX_ONE));
    EXPECT_EQ(tl.x, FX_INT(10));   // NDC (-1, +1) is the top-left corner of the viewport
    EXPECT_EQ(tl.y, FX_INT(20));
    EXPECT_EQ(tl.z, 0);
    EXPECT_EQ(br.x, FX_INT(250));
    EXPECT_EQ(br.y, FX_INT(155));
    EXPECT_EQ(br.z, FX_ONE);
    fx_vec3 sat = fx_perspective_divide(fx_vec4_make(FX_ONE, -FX_ONE, 0, 0));
    EXPECT_EQ(sat.x, FX32_MAX);
    EXPECT_EQ(sat.y, FX32_MIN);
}

TEST(FxMat, InverseAgainstGlm)
{
    Gen g(17);
    ErrorTracker ea("fx_mat4_inverse(affine 3x3)", 0.51), et("fx_mat4_inverse(affine translation)", 1.0),
        eg("fx_mat4_inverse(general)", 1.0), en("fx_mat4_normal_matrix", 0.51);
    for (int i = 0; i < kN; i++) {
        fx_mat4 m = rand_affine(g), inv;
        if (i & 1) {   // far translations too
            m.m[12] = g.fx(-3000, 3000);
            m.m[13] = g.fx(-3000, 3000);
            m.m[14] = g.fx(-3000, 3000);
        }
        ASSERT_EQ(fx_mat4_inverse(&inv, &m), 1);
        glm::dmat4 gi = glm::inverse(G(m));
        double e3 = 0, amax = 0, tmax = 0;
        for (int c = 0; c < 3; c++)
            for (int r = 0; r < 3; r++) {
                e3 = std::max(e3, std::fabs(inv.m[c * 4 + r] - gi[c][r] * kOne));
                amax = std::max(amax, std::fabs(gi[c][r]));
            }
        for (int r = 0; r < 3; r++) tmax = std::max(tmax, std::fabs(G(m)[3][r]));
        ea.check_err(e3, "affine 3x3");
        double tb = 0.5 + 3 * tmax * amax * std::exp2(-15);   // the header's translation bound
        for (int r = 0; r < 3; r++) et.check_err(std::fabs(inv.m[12 + r] - gi[3][r] * kOne) / tb, "translation (units of bound)");
        EXPECT_EQ(inv.m[3] | inv.m[7] | inv.m[11], 0);
        EXPECT_EQ(inv.m[15], FX_ONE);
        fx_mat4 nm;
        ASSERT_EQ(fx_mat4_normal_matrix(&nm, &m), 1);
        glm::dmat3 gn = glm::transpose(glm::inverse(glm::dmat3(G(m))));
        en.check_err(mat_err(nm, glm::dmat4(gn)), "normal");
        fx_mat4 alias = m;   // out aliasing in
        fx_mat4_inverse(&alias, &alias);
        EXPECT_TRUE(mat_eq(alias, inv));

        // General: projection * view, as used to unproject. Bound scales with the condition.
        fx_mat4 p, v, pv;
        fx_mat4_perspective(&p, g.fx(0.5, 2), g.fx(0.5, 2), g.fx(0.1, 2), g.fx(5, 50));
        fx_mat4_look_at(&v, rand_pos(g, 4), rand_pos(g, 4), fx_vec3_make(0, FX_ONE, 0));
        fx_mat4_mul(&pv, &p, &v);
        if (!fx_mat4_inverse(&inv, &pv)) continue;
        glm::dmat4 gpv = G(pv), gpi = glm::inverse(gpv);
        double norm = 0, inorm = 0;
        for (int r = 0; r < 4; r++) {
            double s = 0, si = 0;
            for (int c = 0; c < 4; c++) {
                s += std::fabs(gpv[c][r]);
                si += std::fabs(gpi[c][r]);
            }
            norm = std::max(norm, s);
            inorm = std::max(inorm, si);
        }
        double bound = 1.0 + norm * inorm * inorm * 65536.0 * std::exp2(-17);   // header bound
        eg.check_err(mat_err(inv, gpi) / bound, "general (in units of the bound)");
    }
    fx_mat4 sing, out;
    fx_mat4_scale(&sing, FX_ONE, 0, FX_ONE);
    EXPECT_EQ(fx_mat4_inverse(&out, &sing), 0);
    fx_mat4 id;
    fx_mat4_identity(&id);
    EXPECT_TRUE(mat_eq(out, id));
    sing.m[15] = FX_INT(2);   // non-affine and singular
    EXPECT_EQ(fx_mat4_inverse(&out, &sing), 0);
}

// ---- quaternions ------------------------------------------------------------------------

fx_quat rand_unit_quat(Gen &g)
{
    return fx_quat_from_axis_angle(rand_pos(g, 10), g.fx(-7, 7));
}

TEST(FxQuat, AgainstGlm)
{
    Gen g(18);
    ErrorTracker ef("fx_quat_from_axis_angle", 0.51), em("fx_quat_mul", 0.5), en("fx_quat_normalize", 0.51),
        er("fx_quat_rotate_vec3", 1.0), et("fx_quat_to_mat4", 0.51), es("fx_quat_slerp", 1.0),
        el("fx_quat_nlerp", 0.51), ec("fx_quat_conjugate/dot", 0.5);
    for (int i = 0; i < kN; i++) {
        fx_vec3 axis = (i & 1) ? rand_dir(g) : rand_pos(g, 300);
        fx32 angle = (i % 5 == 0) ? g.any() : g.fx(-7, 7);
        if (G(axis) == glm::dvec3(0)) continue;
        fx_quat q = fx_quat_from_axis_angle(axis, angle);
        ef.check_err(quat_err(q, glm::angleAxis(D(angle), glm::normalize(G(axis)))), "angle " + str(angle));

        fx_quat a = rand_unit_quat(g), b = rand_unit_quat(g);
        em.check_err(quat_err(fx_quat_mul(a, b), G(a) * G(b)), "mul");
        fx_quat big = {g.fx(-100, 100), g.fx(-100, 100), g.fx(-100, 100), g.fx(-100, 100)};
        en.check_err(quat_err(fx_quat_normalize(big), glm::normalize(G(big))), "normalize");
        fx_quat cj = fx_quat_conjugate(a);
        ec.check_err(quat_err(cj, glm::conjugate(G(a))), "conjugate");
        ec.check(fx_quat_dot(a, b), glm::dot(G(a), G(b)) * kOne, "dot");

        // rotation: of the direction of q (q is normalised inside), bound 0.5 + |v| 2^-26 raw
        fx_vec3 v = (i % 3 == 0) ? fx_vec3_make(g.any() / 2, g.any() / 2, g.any() / 2) : rand_pos(g, (i & 1) ? 2 : 1000);
        double tol = 0.5 + glm::length(G(v)) * kOne * std::exp2(-26);
        er.check_err(vec_err(fx_quat_rotate_vec3(a, v), glm::normalize(G(a)) * G(v)) / tol, "rotate (units of bound)");
        fx_mat4 m;
        fx_quat_to_mat4(&m, a);
        et.check_err(mat_err(m, glm::mat4_cast(glm::normalize(G(a)))), "to_mat4");

        fx32 t = g.fx(0, 1);
        glm::dquat ua = glm::normalize(G(a)), ub = glm::normalize(G(b));
        es.check_err(quat_err(fx_quat_slerp(a, b, t), glm::slerp(ua, ub, D(t))), "slerp t " + str(t));
        glm::dquat ubs = glm::dot(ua, ub) < 0 ? -ub : ub;
        glm::dquat lin = glm::normalize(ua * (1 - D(t)) + ubs * D(t));
        el.check_err(quat_err(fx_quat_nlerp(a, b, t), lin), "nlerp");
        // close pairs exercise slerp's small-angle path
        fx_quat c = fx_quat_mul(a, fx_quat_from_axis_angle(rand_dir(g), g.fx(-0.01, 0.01)));
        if (G(c) != glm::dquat(0, 0, 0, 0))
            es.check_err(quat_err(fx_quat_slerp(a, c, t), glm::slerp(ua, glm::normalize(G(c)), D(t))), "slerp near");
    }
    fx_quat id = fx_quat_identity();
    EXPECT_EQ(id.w, FX_ONE);
    EXPECT_EQ(id.x | id.y | id.z, 0);
    fx_quat z = fx_quat_from_axis_angle(fx_vec3_make(0, 0, FX_ONE), FX_HALF_PI);
    fx_vec3 r = fx_quat_rotate_vec3(z, fx_vec3_make(FX_ONE, 0, 0));   // x -> y, as rotate_z
    EXPECT_NEAR(r.y, FX_ONE, 1);
    EXPECT_NEAR(r.x, 0, 1);
    fx_mat4 qm, rm;   // the quaternion's matrix equals the axis-angle matrix
    fx_quat_to_mat4(&qm, fx_quat_from_axis_angle(fx_vec3_make(FX_ONE, FX_INT(2), FX_INT(3)), FX_Q(7, 10)));
    fx_mat4_rotate(&rm, FX_Q(7, 10), fx_vec3_make(FX_ONE, FX_INT(2), FX_INT(3)));
    EXPECT_LE(mat_err(qm, G(rm)), 2.0);
    fx_quat e0 = fx_quat_slerp(z, id, 0), e1 = fx_quat_slerp(z, id, FX_ONE);
    EXPECT_LE(quat_err(e0, G(z)), 1.0);
    EXPECT_LE(quat_err(e1, G(id)), 1.0);
}

} // namespace

namespace {

// Every builder and operation on whole-range and edge inputs: under the san build any
// signed overflow, bad shift or out-of-bounds access fails this test. The properties
// checked are the ones that hold for any input.
TEST(FxMat, WholeRangeInputsAreDefinedBehaviour)
{
    Gen g(19);
    auto pick = [&](int i) { return (i % 3 == 0) ? kEdges[g.bits() % (sizeof kEdges / sizeof kEdges[0])] : g.any(); };
    for (int i = 0; i < 20000; i++) {
        fx32 a = pick(i), b = pick(i + 1), c = pick(i + 2), d = pick(i), e = pick(i + 1), f = pick(i + 2);
        fx_mat4 m, n, o;
        fx_mat4_rotate(&m, a, fx_vec3_make(b, c, d));
        for (fx32 x : m.m) ASSERT_LE(std::abs((double)x), 65536.0 + 2);   // a rotation stays a rotation
        fx_mat4_rotate_x(&m, a);
        fx_mat4_frustum(&m, a, b, c, d, e, f);
        fx_mat4_ortho(&m, a, b, c, d, e, f);
        fx_mat4_ortho_seed(&m, a, b, c, d, e, f);
        fx_mat4_perspective(&m, a, b, c, d);
        fx_mat4_look_at(&m, fx_vec3_make(a, b, c), fx_vec3_make(d, e, f), fx_vec3_make(b, a, f));
        for (int k = 0; k < 16; k++) n.m[k] = pick(i + k);
        fx_mat4_inverse(&o, &n);
        fx_mat4_normal_matrix(&o, &n);
        fx_mat4_mul(&o, &n, &m);
        fx_vec4 v = fx_vec4_make(a, b, c, d);
        fx_mat4_mul_vec4(&n, v);
        fx_mat4_mul_vec4_fast(&n, v);
        fx_mat4_mul_point3(&n, fx_vec3_make(a, b, c));
        fx_vec3 ndc = fx_perspective_divide(v);
        fx_viewport vp = {a >> 8, b >> 8, (c & 0xFFFF), (d & 0xFFFF)};
        fx_viewport_apply(&vp, ndc);
        fx_quat q = {a, b, c, d}, r = {e, f, a, b};
        fx_quat_mul(q, r);
        fx_quat_normalize(q);
        fx_quat_rotate_vec3(q, fx_vec3_make(e, f, a));
        fx_quat_to_mat4(&o, q);
        fx_quat u = fx_quat_slerp(q, r, e & 0xFFFF), w = fx_quat_nlerp(q, r, f & 0xFFFF);
        if (q.x | q.y | q.z | q.w) {   // results of interpolation are unit (or identity)
            double lu = std::sqrt((double)u.x * u.x + (double)u.y * u.y + (double)u.z * u.z + (double)u.w * u.w);
            double lw = std::sqrt((double)w.x * w.x + (double)w.y * w.y + (double)w.z * w.z + (double)w.w * w.w);
            ASSERT_NEAR(lu, 65536.0, 4.0);
            ASSERT_NEAR(lw, 65536.0, 2.0);
        }
        fx_quat_from_axis_angle(fx_vec3_make(a, b, c), d);
        fx_vec3_normalize(fx_vec3_make(a, b, c));
        fx_vec3_cross(fx_vec3_make(a, b, c), fx_vec3_make(d, e, f));
        fx_vec4_length(v);
        fx_lerp(a, b, c);
        fx_atan2(a, b);
    }
}

} // namespace
