/*
 * safety_human.c - skeleton frames -> validated, world-aligned joints -> capsules (§4.1).
 *
 *   p_W = R_W_S p_S + p_W_S, with the fixed alignment T_W_S (§4.1.1, §5.1.1: Rz(-135 deg),
 *   p0 = (-0.20, -0.40, 0.705) m for the thesis' mocap; world-frame traces use the identity).
 *
 * Validation (a failed check rejects the frame and names the cause; the safety layer then goes
 * to FAULT, docs/DESIGN.md §8): order (sequence number and stamp strictly increasing), time (not from
 * the future, not older than LAT_THR on arrival), the tracker's validity flag, every joint
 * tracked, every coordinate finite and inside the room, every bone length inside anatomical
 * bounds and within bone_jump_max of the previous valid frame.
 * Hold-last-good (§4.1.5): between frames, and after a rejected frame, the capsules stay those
 * of the last accepted frame; they are usable (cause NONE) while their age is <= LAT_THR and no
 * frame has been rejected since. Past LAT_THR the track counts as lost: the bone-length
 * reference is dropped, so the next frame re-seeds it (a new person may have entered).
 */
#include "safety.h"

#include "fw_fault.h"

/* Capsule radii (§4.1.3, docs/DESIGN.md §8 defaults). Conservative half-widths of an adult at about
 * the 95th percentile (approximate anthropometric figures: upper-arm circumference ~0.37 m ->
 * radius ~0.059 m; forearm ~0.31 m -> ~0.049 m; chest depth ~0.28 m -> half 0.14 m, chest
 * breadth ~0.34 m -> half 0.17 m; head length ~0.21 m -> half 0.105 m), rounded up to cover
 * clothing and part of the joint-centre tracking error (Kinect-class trackers: 1-3 cm); the
 * rest of the tracking error is the Z_d term of S_p. The shoulders' width beyond the torso
 * radius is covered by the upper-arm capsules, which start at the shoulder joints. */
#define R_UPPER_ARM FW_R(0.06)
#define R_FOREARM FW_R(0.05)
#define R_TORSO FW_R(0.17)
#define R_HEAD FW_R(0.12)
/* Hand sphere: hand length ~0.205 m (95th pct) from the wrist: centre 0.09 m beyond the wrist
 * along the forearm, radius 0.12 m, reaching 0.21 m past the wrist and covering the wrist. */
#define R_HAND FW_R(0.12)
#define HAND_OFFSET FW_R(0.09)
/* Torso keep-out cylinder, diameter 0.40 m (§2.3.3), represented by the capsule of the same
 * radius on the HC-SC axis, which contains the cylinder (conservative). */
#define R_KEEPOUT FW_R(0.20)

/* LAT_THR = 0.1 s: three missed frames at a 30 Hz tracker, and the command expiry of the
 * Franka driver (docs/DESIGN.md §10). It is part of the reaction time T_r in S_p (safety_sp.c). */
#define LAT_THR_US INT64_C(100000)
#define FUTURE_TOL_US INT64_C(5000)
/* A bone that changes by more than 0.10 m between valid frames is a tracking glitch (limb
 * swap, a joint snapping to the background): bone-length noise of such trackers is 1-3 cm. */
#define BONE_JUMP_MAX FW_R(0.10)
#define POS_ABS_MAX FW_R(10.0)

#define ALL_JOINTS_MASK ((1u << SAFETY_NUM_SKEL_JOINTS) - 1u)

typedef struct {
    uint8_t j0, j1;      /* joints */
    fw_real len_min_m;   /* plausible length range [m] */
    fw_real len_max_m;
} bone_t;

static const bone_t BONES[SAFETY_NUM_BONES] = {
    {(uint8_t)SAFETY_J_HC, (uint8_t)SAFETY_J_ABD, FW_R(0.0), FW_R(0.6)},
    {(uint8_t)SAFETY_J_ABD, (uint8_t)SAFETY_J_SPINE, FW_R(0.0), FW_R(0.6)},
    {(uint8_t)SAFETY_J_SPINE, (uint8_t)SAFETY_J_SC, FW_R(0.0), FW_R(0.6)},
    {(uint8_t)SAFETY_J_SC, (uint8_t)SAFETY_J_HEAD, FW_R(0.03), FW_R(0.6)},
    {(uint8_t)SAFETY_J_SC, (uint8_t)SAFETY_J_LS, FW_R(0.03), FW_R(0.4)},
    {(uint8_t)SAFETY_J_LS, (uint8_t)SAFETY_J_LE, FW_R(0.08), FW_R(0.6)},
    {(uint8_t)SAFETY_J_LE, (uint8_t)SAFETY_J_LW, FW_R(0.08), FW_R(0.6)},
    {(uint8_t)SAFETY_J_SC, (uint8_t)SAFETY_J_RS, FW_R(0.03), FW_R(0.4)},
    {(uint8_t)SAFETY_J_RS, (uint8_t)SAFETY_J_RE, FW_R(0.08), FW_R(0.6)},
    {(uint8_t)SAFETY_J_RE, (uint8_t)SAFETY_J_RW, FW_R(0.08), FW_R(0.6)},
};

void safety_human_cfg_default(safety_human_cfg_t *cfg)
{
    if (cfg == NULL) {
        return;
    }
    cfg->tracking_enabled = true;
    cfg->T_W_S.R = fw_m3_rot_z(FW_R(-135.0) * FW_PI / FW_R(180.0));
    cfg->T_W_S.p = fw_v3(FW_R(-0.20), FW_R(-0.40), FW_R(0.705));
    cfg->lat_thr_us = LAT_THR_US;
    cfg->future_tol_us = FUTURE_TOL_US;
    cfg->bone_jump_max = BONE_JUMP_MAX;
    cfg->pos_abs_max = POS_ABS_MAX;
    cfg->r_upper_arm = R_UPPER_ARM;
    cfg->r_forearm = R_FOREARM;
    cfg->r_torso = R_TORSO;
    cfg->r_head = R_HEAD;
    cfg->hand_spheres = true; /* Table 2.1: the hands meet the tool; the forearm ends at W */
    cfg->r_hand = R_HAND;
    cfg->hand_offset = HAND_OFFSET;
    cfg->keepout = false;     /* a supervisory aid (§2.3.3); when on, it counts in d_min */
    cfg->r_keepout = R_KEEPOUT;
}

static bool positive_finite(fw_real x) { return fw_isfinite(x) && (x > FW_R(0.0)); }

fw_status_t safety_human_cfg_check(const safety_human_cfg_t *cfg)
{
    FW_CHECK(cfg != NULL, FW_ERR_ARG);
    const fw_mat3_t *R = &cfg->T_W_S.R;
    if (!fw_m3_isfinite(R) || !fw_v3_isfinite(cfg->T_W_S.p)) {
        return FW_ERR_NANINF;
    }
    const fw_mat3_t RtR = fw_m3_mul_t(R, R);
    for (uint32_t i = 0u; i < 3u; i++) {
        for (uint32_t j = 0u; j < 3u; j++) {
            const fw_real e = RtR.m[i][j] - ((i == j) ? FW_R(1.0) : FW_R(0.0));
            if (fw_fabs(e) > FW_R(1e-4)) {
                return FW_ERR_ARG; /* not a rotation */
            }
        }
    }
    const bool radii_ok = positive_finite(cfg->r_upper_arm) && positive_finite(cfg->r_forearm) &&
                          positive_finite(cfg->r_torso) && positive_finite(cfg->r_head) &&
                          positive_finite(cfg->r_hand) && positive_finite(cfg->r_keepout) &&
                          fw_isfinite(cfg->hand_offset) && (cfg->hand_offset >= FW_R(0.0));
    if (!radii_ok || !positive_finite(cfg->bone_jump_max) || !positive_finite(cfg->pos_abs_max) ||
        (cfg->lat_thr_us <= 0) || (cfg->future_tol_us < 0)) {
        return FW_ERR_ARG;
    }
    return FW_OK;
}

static void caps_clear(safety_capsule_t cap[SAFETY_NUM_HUMAN_CAPSULES])
{
    for (uint32_t c = 0u; c < SAFETY_NUM_HUMAN_CAPSULES; c++) {
        cap[c].a = fw_v3_zero();
        cap[c].b = fw_v3_zero();
        cap[c].radius = FW_R(0.0);
        cap[c].active = false;
    }
}

static void set_cap(safety_capsule_t *c, fw_vec3_t a, fw_vec3_t b, fw_real r, bool active)
{
    c->a = a;
    c->b = b;
    c->radius = r;
    c->active = active;
}

void safety_human_capsules(const safety_human_cfg_t *cfg, const fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS],
                           safety_capsule_t cap[SAFETY_NUM_HUMAN_CAPSULES])
{
    if ((cfg == NULL) || (p_W == NULL) || (cap == NULL)) {
        return;
    }
    caps_clear(cap);
    const fw_vec3_t *p = p_W;
    /* §4.1.3: c1 (RS, RE), c2 (RE, RW), c3 (LS, LE), c4 (LE, LW), c5 (ABD, SPINE), head sphere */
    set_cap(&cap[SAFETY_HCAP_R_UPPER], p[SAFETY_J_RS], p[SAFETY_J_RE], cfg->r_upper_arm, true);
    set_cap(&cap[SAFETY_HCAP_R_FORE], p[SAFETY_J_RE], p[SAFETY_J_RW], cfg->r_forearm, true);
    set_cap(&cap[SAFETY_HCAP_L_UPPER], p[SAFETY_J_LS], p[SAFETY_J_LE], cfg->r_upper_arm, true);
    set_cap(&cap[SAFETY_HCAP_L_FORE], p[SAFETY_J_LE], p[SAFETY_J_LW], cfg->r_forearm, true);
    set_cap(&cap[SAFETY_HCAP_TORSO], p[SAFETY_J_ABD], p[SAFETY_J_SPINE], cfg->r_torso, true);
    set_cap(&cap[SAFETY_HCAP_HEAD], p[SAFETY_J_HEAD], p[SAFETY_J_HEAD], cfg->r_head, true);
    /* hands: centre hand_offset beyond the wrist along elbow -> wrist */
    const fw_vec3_t u_r = fw_v3_normalize(fw_v3_sub(p[SAFETY_J_RW], p[SAFETY_J_RE]), FW_R(1e-6));
    const fw_vec3_t u_l = fw_v3_normalize(fw_v3_sub(p[SAFETY_J_LW], p[SAFETY_J_LE]), FW_R(1e-6));
    const fw_vec3_t h_r = fw_v3_axpy(p[SAFETY_J_RW], cfg->hand_offset, u_r);
    const fw_vec3_t h_l = fw_v3_axpy(p[SAFETY_J_LW], cfg->hand_offset, u_l);
    set_cap(&cap[SAFETY_HCAP_R_HAND], h_r, h_r, cfg->r_hand, cfg->hand_spheres);
    set_cap(&cap[SAFETY_HCAP_L_HAND], h_l, h_l, cfg->r_hand, cfg->hand_spheres);
    set_cap(&cap[SAFETY_HCAP_KEEPOUT], p[SAFETY_J_HC], p[SAFETY_J_SC], cfg->r_keepout, cfg->keepout);
}

fw_status_t safety_human_init(safety_human_t *h, const safety_human_cfg_t *cfg)
{
    FW_CHECK(h != NULL, FW_ERR_ARG);
    h->have_good = false;
    h->bones_ref = false;
    h->t_good_us = 0;
    h->seq_good = 0u;
    h->now_prev_us = 0;
    h->now_primed = false;
    for (uint32_t j = 0u; j < SAFETY_NUM_SKEL_JOINTS; j++) {
        h->p_W[j] = fw_v3_zero();
    }
    for (uint32_t b = 0u; b < SAFETY_NUM_BONES; b++) {
        h->bone_len[b] = FW_R(0.0);
    }
    caps_clear(h->cap);
    h->cause = SAFETY_CAUSE_NO_DATA;
    h->rejected = SAFETY_CAUSE_NONE;
    h->age_us = 0;
    h->fresh = false;
    if ((cfg == NULL) || (safety_human_cfg_check(cfg) != FW_OK)) {
        h->cause = SAFETY_CAUSE_CONFIG;
        return FW_ERR_ARG;
    }
    return FW_OK;
}

/* Marker for a resent frame (same sequence number): ignored, neither accepted nor a fault. */
#define CAUSE_DUPLICATE SAFETY_CAUSE_COUNT

/* Checks of one frame, in order; fills p_W and len on success. */
static safety_cause_t check_frame(const safety_human_t *h, const safety_human_cfg_t *cfg,
                                  const safety_skeleton_t *f, int64_t now_us,
                                  fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS],
                                  fw_real len[SAFETY_NUM_BONES])
{
    if (h->have_good) {
        const uint32_t dseq = f->seq - h->seq_good; /* serial-number arithmetic (wraps) */
        if (dseq == 0u) {
            return CAUSE_DUPLICATE;
        }
        if ((dseq >= 0x80000000u) || (f->t_us <= h->t_good_us)) {
            return SAFETY_CAUSE_OUT_OF_ORDER;
        }
    }
    /* both stamps are >= 0 here, so the differences cannot overflow */
    if ((f->t_us < 0) || ((f->t_us - now_us) > cfg->future_tol_us)) {
        return SAFETY_CAUSE_TIME_RANGE;
    }
    if ((now_us - f->t_us) > cfg->lat_thr_us) {
        return SAFETY_CAUSE_STALE; /* already too old when it arrived */
    }
    if (!f->valid) {
        return SAFETY_CAUSE_FRAME_INVALID;
    }
    if ((f->joint_mask & ALL_JOINTS_MASK) != ALL_JOINTS_MASK) {
        return SAFETY_CAUSE_MISSING_JOINT;
    }
    for (uint32_t j = 0u; j < SAFETY_NUM_SKEL_JOINTS; j++) {
        if (!fw_v3_isfinite(f->p_S[j])) {
            return SAFETY_CAUSE_NONFINITE;
        }
    }
    for (uint32_t j = 0u; j < SAFETY_NUM_SKEL_JOINTS; j++) {
        p_W[j] = fw_tf_apply(&cfg->T_W_S, f->p_S[j]); /* §4.1.1 world alignment */
        for (uint32_t k = 0u; k < 3u; k++) {
            if (!(fw_fabs(p_W[j].v[k]) <= cfg->pos_abs_max)) {
                return SAFETY_CAUSE_BONE_RANGE; /* outside the room (or overflowed) */
            }
        }
    }
    for (uint32_t b = 0u; b < SAFETY_NUM_BONES; b++) {
        len[b] = fw_v3_norm(fw_v3_sub(p_W[BONES[b].j1], p_W[BONES[b].j0]));
        if ((len[b] < BONES[b].len_min_m) || (len[b] > BONES[b].len_max_m)) {
            return SAFETY_CAUSE_BONE_RANGE;
        }
    }
    if (h->bones_ref) {
        for (uint32_t b = 0u; b < SAFETY_NUM_BONES; b++) {
            if (fw_fabs(len[b] - h->bone_len[b]) > cfg->bone_jump_max) {
                return SAFETY_CAUSE_BONE_JUMP;
            }
        }
    }
    return SAFETY_CAUSE_NONE;
}

static void accept(safety_human_t *h, const safety_human_cfg_t *cfg, const safety_skeleton_t *f,
                   const fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS], const fw_real len[SAFETY_NUM_BONES])
{
    for (uint32_t j = 0u; j < SAFETY_NUM_SKEL_JOINTS; j++) {
        h->p_W[j] = p_W[j];
    }
    for (uint32_t b = 0u; b < SAFETY_NUM_BONES; b++) {
        h->bone_len[b] = len[b];
    }
    safety_human_capsules(cfg, h->p_W, h->cap);
    h->have_good = true;
    h->bones_ref = true;
    h->t_good_us = f->t_us;
    h->seq_good = f->seq;
    h->cause = SAFETY_CAUSE_NONE; /* a good frame clears a latched rejection */
    h->fresh = true;
}

fw_status_t safety_human_update(safety_human_t *h, const safety_human_cfg_t *cfg,
                                const safety_skeleton_t *frame, int64_t now_us)
{
    FW_CHECK(h != NULL, FW_ERR_ARG);
    h->fresh = false;
    h->rejected = SAFETY_CAUSE_NONE;
    if ((cfg == NULL) || (safety_human_cfg_check(cfg) != FW_OK)) {
        h->cause = SAFETY_CAUSE_CONFIG;
        return FW_ERR_ARG;
    }
    if (!cfg->tracking_enabled) {
        caps_clear(h->cap); /* nobody in the cell: nothing to measure, nothing to fault on */
        h->cause = SAFETY_CAUSE_NONE;
        h->age_us = 0;
        return FW_OK;
    }
    /* the controller clock must be >= 0 and must not run backwards */
    const bool clock_bad = (now_us < 0) || (h->now_primed && (now_us < h->now_prev_us));
    if (!clock_bad) {
        h->now_prev_us = now_us;
        h->now_primed = true;
    }
    if ((frame != NULL) && !clock_bad) {
        fw_vec3_t p_W[SAFETY_NUM_SKEL_JOINTS];
        fw_real len[SAFETY_NUM_BONES];
        const safety_cause_t c = check_frame(h, cfg, frame, now_us, p_W, len);
        if (c == SAFETY_CAUSE_NONE) {
            accept(h, cfg, frame, p_W, len);
        } else if (c != CAUSE_DUPLICATE) {
            h->rejected = c;
            h->cause = c; /* latched until the next accepted frame */
        } else {
            /* duplicate: ignored */
        }
    }
    if (clock_bad) {
        h->cause = SAFETY_CAUSE_TIME_RANGE;
    } else if (h->have_good) {
        h->age_us = now_us - h->t_good_us;
        if (h->age_us > cfg->lat_thr_us) {
            h->bones_ref = false; /* track lost: the next frame re-seeds the bone reference */
            if (h->cause == SAFETY_CAUSE_NONE) {
                h->cause = SAFETY_CAUSE_STALE; /* hold-last-good ends at LAT_THR (§4.1.5) */
            }
        }
    } else {
        h->age_us = 0;
        if (h->cause == SAFETY_CAUSE_NONE) {
            h->cause = SAFETY_CAUSE_NO_DATA;
        }
    }
    return (h->cause == SAFETY_CAUSE_NONE) ? FW_OK : FW_ERR_STATE;
}
