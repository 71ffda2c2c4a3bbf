/* included by self_contained_fail.msl */
