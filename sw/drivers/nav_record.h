/*
 * The navigation record the NCU sends once per epoch over the UART (60 bytes,
 * big-endian; layout in ncu.studies.cores.uart and ncu.navrecord): sync 0xA5 0x5A,
 * message id, payload length 52, t (float64), lat, lon (float64, rad), h (float32, m),
 * vE vN vU (float32, m/s), roll pitch heading (float32, rad), status (uint16), and the
 * Fletcher-16 checksum of bytes 2..57.
 */
#ifndef NCU_NAV_RECORD_H
#define NCU_NAV_RECORD_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define NCU_NAV_RECORD_BYTES 60u
#define NCU_NAV_RECORD_ID    0x01u

typedef struct {
    double t;          /* GPS time of week, s */
    double lat, lon;   /* geodetic latitude, longitude, rad */
    float h;           /* ellipsoidal height, m */
    float v_enu[3];    /* velocity east, north, up, m/s */
    float rph[3];      /* roll, pitch, heading, rad */
    uint16_t status;   /* GNSS used / outage / filter mode bits */
} ncu_nav_fields;

/* Packs one record into out[60]; returns NCU_NAV_RECORD_BYTES. */
unsigned ncu_nav_record_pack(const ncu_nav_fields *f, uint8_t out[60]);

/* Fletcher-16 of n bytes: (sum2 << 8) | sum1, both mod 255. */
uint16_t ncu_fletcher16(const uint8_t *p, unsigned n);

#ifdef __cplusplus
}
#endif

#endif /* NCU_NAV_RECORD_H */
