/* Detune firmware — a field table's rows (config_fields.h, output_fields.h)
 * as code: the macros each pass expands the table with. Not a public header.
 *
 * Every expansion site names its stream `w` (writing) or `r` (reading), the
 * record `rec`, and for the check pass `bad` (the first refused field's name,
 * NULL while none). Arrays are walked from the row's first element; every
 * loop is bounded by the row's count.
 */
#ifndef DETUNE_LINK_FIELD_CODEC_H
#define DETUNE_LINK_FIELD_CODEC_H

#include "../math/byte_stream.h"

/* Bytes on the line per element of a kind. */
#define DTN_FIELD_REAL_BYTES 8u
#define DTN_FIELD_WORD_BYTES 4u
#define DTN_FIELD_BOOL_BYTES 1u

/* ---- the record's size: `0u DTN_LINK_..._FIELDS(SIZE_...)` --------------- */
#define DTN_FIELD_SIZE_REAL(path, count)             +DTN_FIELD_REAL_BYTES *(size_t)(count)
#define DTN_FIELD_SIZE_ENUM(path, count, type, last) +DTN_FIELD_WORD_BYTES *(size_t)(count)
#define DTN_FIELD_SIZE_WORD(path, count)             +DTN_FIELD_WORD_BYTES *(size_t)(count)
#define DTN_FIELD_SIZE_BOOL(path, count)             +DTN_FIELD_BOOL_BYTES *(size_t)(count)

/* ---- writing ------------------------------------------------------------- */
#define DTN_FIELD_PUT_REAL(path, count)                \
    for (size_t i_ = 0u; i_ < (size_t)(count); ++i_) { \
        dtn_byte_put_real(w, (&rec->path)[i_]);        \
    }
#define DTN_FIELD_PUT_ENUM(path, count, type, last)                                           \
    for (size_t i_ = 0u; i_ < (size_t)(count); ++i_) {                                        \
        dtn_byte_put(w, (uint64_t)(uint32_t)(int32_t)(&rec->path)[i_], DTN_FIELD_WORD_BYTES); \
    }
#define DTN_FIELD_PUT_I32(path, count)                                               \
    for (size_t i_ = 0u; i_ < (size_t)(count); ++i_) {                               \
        dtn_byte_put(w, (uint64_t)(uint32_t)(&rec->path)[i_], DTN_FIELD_WORD_BYTES); \
    }
#define DTN_FIELD_PUT_U32(path, count)                                     \
    for (size_t i_ = 0u; i_ < (size_t)(count); ++i_) {                     \
        dtn_byte_put(w, (uint64_t)(&rec->path)[i_], DTN_FIELD_WORD_BYTES); \
    }
#define DTN_FIELD_PUT_BOOL(path, count)                                    \
    for (size_t i_ = 0u; i_ < (size_t)(count); ++i_) {                     \
        dtn_byte_put(w, (&rec->path)[i_] ? 1u : 0u, DTN_FIELD_BOOL_BYTES); \
    }

/* ---- checking (reads, stores nothing): the first refused field -> bad ---- */
#define DTN_FIELD_CHECK_REAL(path, count)                        \
    for (size_t i_ = 0u; i_ < (size_t)(count); ++i_) {           \
        (void)dtn_byte_get_real(r);                              \
        if ((!r->representable || !r->numeric) && bad == NULL) { \
            bad = #path;                                         \
        }                                                        \
    }
#define DTN_FIELD_CHECK_ENUM(path, count, type, last)                                \
    for (size_t i_ = 0u; i_ < (size_t)(count); ++i_) {                               \
        const int32_t v_ = (int32_t)(uint32_t)dtn_byte_get(r, DTN_FIELD_WORD_BYTES); \
        if ((v_ < 0 || v_ > (int32_t)(last)) && bad == NULL) {                       \
            bad = #path;                                                             \
        }                                                                            \
    }
#define DTN_FIELD_CHECK_WORD(path, count)              \
    for (size_t i_ = 0u; i_ < (size_t)(count); ++i_) { \
        (void)dtn_byte_get(r, DTN_FIELD_WORD_BYTES);   \
    }
#define DTN_FIELD_CHECK_BOOL(path, count)                                \
    for (size_t i_ = 0u; i_ < (size_t)(count); ++i_) {                   \
        if (dtn_byte_get(r, DTN_FIELD_BOOL_BYTES) > 1u && bad == NULL) { \
            bad = #path;                                                 \
        }                                                                \
    }

/* ---- storing (after a check pass found nothing) -------------------------- */
#define DTN_FIELD_GET_REAL(path, count)                \
    for (size_t i_ = 0u; i_ < (size_t)(count); ++i_) { \
        (&rec->path)[i_] = dtn_byte_get_real(r);       \
    }
#define DTN_FIELD_GET_ENUM(path, count, type, last)                                        \
    for (size_t i_ = 0u; i_ < (size_t)(count); ++i_) {                                     \
        (&rec->path)[i_] = (type)(int32_t)(uint32_t)dtn_byte_get(r, DTN_FIELD_WORD_BYTES); \
    }
#define DTN_FIELD_GET_I32(path, count)                                               \
    for (size_t i_ = 0u; i_ < (size_t)(count); ++i_) {                               \
        (&rec->path)[i_] = (int32_t)(uint32_t)dtn_byte_get(r, DTN_FIELD_WORD_BYTES); \
    }
#define DTN_FIELD_GET_U32(path, count)                                      \
    for (size_t i_ = 0u; i_ < (size_t)(count); ++i_) {                      \
        (&rec->path)[i_] = (uint32_t)dtn_byte_get(r, DTN_FIELD_WORD_BYTES); \
    }
#define DTN_FIELD_GET_BOOL(path, count)                                 \
    for (size_t i_ = 0u; i_ < (size_t)(count); ++i_) {                  \
        (&rec->path)[i_] = dtn_byte_get(r, DTN_FIELD_BOOL_BYTES) != 0u; \
    }

/* ---- the layout id: `h = dtn_field_hash_row(h, ...)` a row (no table of pointers: no data) --- */
#define DTN_FIELD_HASH_REAL(path, count)             h = dtn_field_hash_row(h, #path, 'R', (uint32_t)(count));
#define DTN_FIELD_HASH_ENUM(path, count, type, last) h = dtn_field_hash_row(h, #path, 'E', (uint32_t)(count));
#define DTN_FIELD_HASH_I32(path, count)              h = dtn_field_hash_row(h, #path, 'I', (uint32_t)(count));
#define DTN_FIELD_HASH_U32(path, count)              h = dtn_field_hash_row(h, #path, 'U', (uint32_t)(count));
#define DTN_FIELD_HASH_BOOL(path, count)             h = dtn_field_hash_row(h, #path, 'B', (uint32_t)(count));

/* FNV-1a 32's offset basis: the hash of no row. */
#define DTN_FIELD_HASH_START 2166136261u

/* FNV-1a 32 of h continued over a row's name, kind letter ('R' real, 'E' enum, 'I' int32,
 * 'U' uint32, 'B' bool) and count (4 bytes, little-endian). */
uint32_t dtn_field_hash_row(uint32_t h, const char *name, char kind, uint32_t count);

#endif
