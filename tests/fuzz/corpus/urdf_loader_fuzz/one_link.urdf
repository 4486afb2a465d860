<robot name="one_link"><link name="only"/></robot>
