<robot name="o&e_l"><link name="only"/></robot>
