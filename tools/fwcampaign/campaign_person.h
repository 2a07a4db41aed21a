/*
 * campaign_person.h - the campaign's person: the true joint positions of a scripted person at
 * time t (1-3 approaches, campaign_episode.h), with bone lengths kept exactly (rigid torso,
 * two-link arms), so the firmware's tracker-plausibility checks see a real person.
 *
 * Anthropometry as firmware/sim's synthetic person (adult, about the 50th percentile); the
 * person stands on the -y side facing +y (its right is +x). Joint order safety_joint_t.
 */
#ifndef CAMPAIGN_PERSON_H
#define CAMPAIGN_PERSON_H

#include "campaign_episode.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PERSON_NUM_JOINTS 11u
#define PERSON_HIP_HEIGHT 0.95      /* [m] above the floor */
#define PERSON_ABD_HEIGHT 1.10
#define PERSON_SPINE_HEIGHT 1.35
#define PERSON_SHOULDER_HEIGHT 1.42
#define PERSON_HEAD_HEIGHT 1.62
#define PERSON_HALF_SHOULDER 0.20   /* [m] shoulder centre to each shoulder joint (x) */
#define PERSON_UPPER_ARM 0.30       /* [m] shoulder - elbow */
#define PERSON_FOREARM 0.27         /* [m] elbow - wrist */

/* True joint positions p_W[j][0..2] [m, W] at time t [s]. */
void person_pose_W(const episode_t *ep, double t, double p_W[PERSON_NUM_JOINTS][3]);

/* The right wrist's rest point when the body stands at (x, y) [m, W]. */
void person_rest_wrist_W(double x, double y, double out[3]);

#ifdef __cplusplus
}
#endif

#endif /* CAMPAIGN_PERSON_H */
