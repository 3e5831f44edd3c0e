/* engine/rig.c - see rig.h. */
#include "rig.h"

#include <stdint.h>
#include <string.h>

#include "session.h"

/* FNV-1a over the bytes of a string and a separator: the seed of one
 * value's draw. Not a secret: the secret is in the rig number. */
static uint64_t fnv(uint64_t h, const char *s)
{
	for (; *s; s++) {
		h ^= (unsigned char)*s;
		h *= 0x100000001b3ULL;
	}
	h ^= 0xff; /* the separator, so "ab"+"c" and "a"+"bc" differ */
	return h * 0x100000001b3ULL;
}

/* splitmix64's finaliser: spreads every bit of h over the result. */
static uint64_t mix(uint64_t z)
{
	z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
	z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
	return z ^ (z >> 31);
}

void rig_draw(const lab_ops *lab, const char *id, double *factor)
{
	for (size_t j = 0; j < lab->nvary; j++) {
		uint64_t h;
		double u;

		if (!id || !*id) {
			factor[j] = 1;
			continue;
		}
		h = fnv(fnv(fnv(0xcbf29ce484222325ULL, id), lab->id), lab->vary[j].name);
		/* 53 bits: u uniform in [0, 1) on the doubles' grid */
		u = (double)(mix(h) >> 11) * 0x1.0p-53;
		factor[j] = 1 + lab->vary[j].spread * (2 * u - 1);
	}
}

int rig_id_valid(const char *id)
{
	size_t n = strlen(id);

	if (n != RIG_ID_LEN)
		return -1;
	for (size_t i = 0; i < n; i++)
		if (!((id[i] >= '0' && id[i] <= '9') || (id[i] >= 'a' && id[i] <= 'f')))
			return -1;
	return 0;
}
