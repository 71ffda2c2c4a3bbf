/* included many times by include_many.msl */
