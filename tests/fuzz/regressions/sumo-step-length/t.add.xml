<additional><vType id="car_t" vClass="passenger" length="4.5" maxSpeed="25" sigma="0"/></additional>
