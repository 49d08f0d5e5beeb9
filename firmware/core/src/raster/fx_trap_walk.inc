/*
 * fx_trap_walk.inc — the body of a trapezoid walker, included inside a function that has
 * `fx_trap *t` in scope. The includer defines:
 *   FX_TRAP_RUN(p, d, n, x, y, z, r, g, b, a)  draw n pixels from colour address p, depth
 *                                             address d (NULL: none), frame (x, y)
 *   FX_TRAP_BPP     bytes per pixel of the colour row (1 for MONO1 page rows)
 *   FX_TRAP_MONO    1 for the MONO1 page layout (a page row holds 8 pixel rows)
 *   FX_TRAP_DEPTH   1: depth rows present, 0: absent, -1: decided by t->drow at run time
 * Everything that moves is written back (edges, left-edge values, row pointers), so a
 * triangle's second half continues where the first stopped.
 */
{
    fx_edge l = t->l, r = t->r;
    const int w = t->width;
    const size_t stride = (size_t)t->stride;
    uint8_t *row = t->row;
    uint16_t *drow = t->drow;
    uint32_t z = t->z, cr = t->r_, cg = t->g, cb = t->b, ca = t->a;
    const uint32_t dz = t->dz, dr = t->dr, dg = t->dg, db = t->db, da = t->da;
    const uint32_t sz = t->sz, sr = t->sr, sg = t->sg, sb = t->sb, sa = t->sa;
    int y = t->y;
    const int yend = t->yend;
    (void)drow;
    for (; y < yend; y++) {
        int x0 = l.x, x1 = r.x > w ? w : r.x;
        uint32_t pz = z, pr = cr, pg = cg, pb = cb, pa = ca;
        if (x0 < 0) {
            uint32_t off = (uint32_t)-x0;
            pz += off * dz, pr += off * dr, pg += off * dg, pb += off * db, pa += off * da;
            x0 = 0;
        }
        if (x0 < x1) {
#if FX_TRAP_DEPTH > 0
            uint16_t *dp = drow + x0;
#elif FX_TRAP_DEPTH == 0
            uint16_t *dp = NULL;
#else
            uint16_t *dp = drow ? drow + x0 : NULL;
#endif
            FX_TRAP_RUN(row + (size_t)x0 * FX_TRAP_BPP, dp, x1 - x0, x0, y, pz, pr, pg, pb, pa);
        }
        l.x += l.q;
        l.e -= l.r;
        z += sz, cr += sr, cg += sg, cb += sb, ca += sa;
        if (l.e < 0) {
            l.e += l.d;
            l.x++;
            z += dz, cr += dr, cg += dg, cb += db, ca += da;
        }
        r.x += r.q;
        r.e -= r.r;
        if (r.e < 0) {
            r.e += r.d;
            r.x++;
        }
#if FX_TRAP_MONO
        if (((y + 1 - t->band_y0) & 7) == 0)
            row += stride;
#else
        row += stride;
#endif
#if FX_TRAP_DEPTH > 0
        drow += w;
#elif FX_TRAP_DEPTH < 0
        if (drow)
            drow += w;
#endif
    }
    t->l = l;
    t->r = r;
    t->z = z, t->r_ = cr, t->g = cg, t->b = cb, t->a = ca;
    t->row = row;
    t->drow = drow;
}
