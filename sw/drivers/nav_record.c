/* The navigation record: see nav_record.h. */
#include "nav_record.h"

#include <string.h>

static uint8_t *put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
    return p + 4;
}

static uint8_t *put_f32(uint8_t *p, float f)
{
    uint32_t v;
    memcpy(&v, &f, sizeof v);
    return put_u32(p, v);
}

static uint8_t *put_f64(uint8_t *p, double d)
{
    uint64_t v;
    memcpy(&v, &d, sizeof v);
    p = put_u32(p, (uint32_t)(v >> 32));
    return put_u32(p, (uint32_t)v);
}

uint16_t ncu_fletcher16(const uint8_t *p, unsigned n)
{
    unsigned s1 = 0, s2 = 0, i;

    for (i = 0; i < n; i++) {
        s1 = (s1 + p[i]) % 255u;
        s2 = (s2 + s1) % 255u;
    }
    return (uint16_t)((s2 << 8) | s1);
}

unsigned ncu_nav_record_pack(const ncu_nav_fields *f, uint8_t out[60])
{
    uint8_t *p = out;
    uint16_t sum;
    unsigned i;

    *p++ = 0xA5u;
    *p++ = 0x5Au;
    *p++ = NCU_NAV_RECORD_ID;
    *p++ = (uint8_t)(NCU_NAV_RECORD_BYTES - 8u);
    p = put_f64(p, f->t);
    p = put_f64(p, f->lat);
    p = put_f64(p, f->lon);
    p = put_f32(p, f->h);
    for (i = 0; i < 3; i++) {
        p = put_f32(p, f->v_enu[i]);
    }
    for (i = 0; i < 3; i++) {
        p = put_f32(p, f->rph[i]);
    }
    *p++ = (uint8_t)(f->status >> 8);
    *p++ = (uint8_t)f->status;
    sum = ncu_fletcher16(out + 2, 56u);
    *p++ = (uint8_t)(sum >> 8);
    *p = (uint8_t)sum;
    return NCU_NAV_RECORD_BYTES;
}
